// Why DDS-Security would refuse a participant's files, found with OpenSSL the way Fast
// DDS's builtin plugins check them (PKIDH.cpp and Permissions.cpp of Fast DDS 2.9), so
// that a refusal names the file and the reason instead of "cannot create participant".
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <memory>
#include <string>

#include "autotrans/runtime/node.hpp"

namespace autotrans::runtime {

namespace {

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreContext = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

Cert read_certificate(const std::string& file) {
  Bio in(BIO_new_file(file.c_str(), "r"));
  if (!in) return nullptr;
  return Cert(PEM_read_bio_X509(in.get(), nullptr, nullptr, nullptr));
}

std::string date_of(const ASN1_TIME* time) {
  struct tm parts {};
  if (ASN1_TIME_to_tm(time, &parts) != 1) return "?";
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M UTC", &parts);
  return text;
}

Store store_of(X509* ca) {
  Store store(X509_STORE_new());
  if (store && ca) X509_STORE_add_cert(store.get(), ca);
  return store;
}

// The S/MIME document verified against the CA as the access-control plugin does.
bool signed_by(const std::string& file, X509_STORE* store) {
  Bio in(BIO_new_file(file.c_str(), "r"));
  if (!in) return false;
  BIO* content = nullptr;
  Pkcs7 document(SMIME_read_PKCS7(in.get(), &content));
  Bio content_owner(content);
  if (!document) return false;
  Bio out(BIO_new(BIO_s_mem()));
  const bool ok = PKCS7_verify(document.get(), nullptr, store, content, out.get(), PKCS7_TEXT) == 1;
  ERR_clear_error();
  return ok;
}

}  // namespace

std::optional<double> certificate_days_left(const std::string& certificate_file, std::time_t now) {
  const Cert certificate = read_certificate(certificate_file);
  if (!certificate) return std::nullopt;
  int days = 0, seconds = 0;
  ASN1_TIME* at = ASN1_TIME_set(nullptr, now);
  const bool ok = ASN1_TIME_diff(&days, &seconds, at, X509_get0_notAfter(certificate.get())) == 1;
  ASN1_TIME_free(at);
  if (!ok) return std::nullopt;
  return days + seconds / 86400.0;
}

std::string security_problem(const SecurityFiles& files, std::time_t now) {
  const Cert ca = read_certificate(files.identity_ca);
  if (!ca) return files.identity_ca + " is not a PEM certificate";
  const Cert certificate = read_certificate(files.certificate);
  if (!certificate) return files.certificate + " is not a PEM certificate";
  if (X509_cmp_time(X509_get0_notAfter(certificate.get()), &now) < 0)
    return "the certificate " + files.certificate + " expired on " + date_of(X509_get0_notAfter(certificate.get()));
  if (X509_cmp_time(X509_get0_notBefore(certificate.get()), &now) > 0)
    return "the certificate " + files.certificate + " is valid only from " +
           date_of(X509_get0_notBefore(certificate.get())) + " (is this host's clock right?)";
  Store store = store_of(ca.get());
  StoreContext context(X509_STORE_CTX_new());
  if (!store || !context) return "OpenSSL could not check the files";
  X509_STORE_CTX_init(context.get(), store.get(), certificate.get(), nullptr);
  if (X509_verify_cert(context.get()) != 1)
    return "the certificate " + files.certificate + " is not signed by " + files.identity_ca + " (" +
           X509_verify_cert_error_string(X509_STORE_CTX_get_error(context.get())) + ")";
  Store permissions_store = store_of(read_certificate(files.permissions_ca).get());
  if (!signed_by(files.permissions, permissions_store.get()))
    return files.permissions + " does not verify against " + files.permissions_ca +
           " (altered after signing, or signed by another CA)";
  if (!signed_by(files.governance, permissions_store.get()))
    return files.governance + " does not verify against " + files.permissions_ca +
           " (altered after signing, or signed by another CA)";
  return "the certificate, permissions and governance verify, so the key, the permissions' subject or validity, "
         "or the governance's content was refused (Fast DDS's log above says which)";
}

}  // namespace autotrans::runtime
