// An input as a contract sample decoded from CDR (tests/fuzz/README.md).
#pragma once

#include <cstddef>
#include <cstdint>

#include "cdr_decode.hpp"  // components/cli: the recorder's decoder, PubSubType::deserialize

namespace autotrans::fuzz {

// The input as a sample of T, decoded as a DataReader does (the type's PubSubType over
// the serialized payload, 4-byte encapsulation header first); false when it is none.
template <class T>
bool as_sample(const uint8_t* data, size_t size, T& sample) {
  static cli::CdrDecoder<T> decoder;
  return decoder.decode(data, size, sample);
}

}  // namespace autotrans::fuzz
