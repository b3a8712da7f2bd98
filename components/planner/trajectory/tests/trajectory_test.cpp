#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "autotrans/planner/trajectory.hpp"

namespace autotrans::planner {
namespace {

// Two degree-7 pieces with distinct, known coefficients.
PayloadTrajectory two_pieces() {
  PolynomialPiece a, b;
  a.duration = 0.5;
  a.coefficients.resize(3, 8);
  b.duration = 1.25;
  b.coefficients.resize(3, 8);
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j < 8; ++j) {
      a.coefficients(k, j) = 0.1 * (k + 1) + 0.01 * j * (j % 2 == 0 ? 1 : -1);
      b.coefficients(k, j) = -0.2 * (k + 1) + 0.03 * j;
    }
  }
  return PayloadTrajectory({a, b});
}

TEST(PayloadTrajectory, DerivativesAreThoseOfThePolynomial) {
  const PayloadTrajectory trajectory = two_pieces();
  EXPECT_DOUBLE_EQ(trajectory.duration(), 1.75);
  EXPECT_EQ(trajectory.degree(), 7);
  const auto& c = trajectory.pieces()[1].coefficients;
  const double tau = 0.4;  // global 0.9 is in piece 1
  for (int k = 0; k < 3; ++k) {
    double p = 0, v = 0, a = 0, s = 0;
    for (int j = 0; j < 8; ++j) {
      p += c(k, j) * std::pow(tau, j);
      if (j >= 1) v += j * c(k, j) * std::pow(tau, j - 1);
      if (j >= 2) a += j * (j - 1) * c(k, j) * std::pow(tau, j - 2);
      if (j >= 4) s += j * (j - 1) * (j - 2) * (j - 3) * c(k, j) * std::pow(tau, j - 4);
    }
    EXPECT_NEAR(trajectory.derivative(0.9, 0)[k], p, 1e-14);
    EXPECT_NEAR(trajectory.derivative(0.9, 1)[k], v, 1e-13);
    EXPECT_NEAR(trajectory.derivative(0.9, 2)[k], a, 1e-12);
    EXPECT_NEAR(trajectory.derivative(0.9, 4)[k], s, 1e-11);
    EXPECT_EQ(trajectory.derivative(0.9, 8)[k], 0.0);
    EXPECT_NEAR(trajectory.derivative(0.9, 7)[k], 5040.0 * c(k, 7), 1e-9);
  }
}

TEST(PayloadTrajectory, LocateClampsAndSplitsAtPieceStarts) {
  const PayloadTrajectory trajectory = two_pieces();
  double tau = -1;
  EXPECT_EQ(trajectory.locate(-3.0, tau), 0u);
  EXPECT_EQ(tau, 0.0);
  EXPECT_EQ(trajectory.locate(0.5, tau), 1u);
  EXPECT_EQ(tau, 0.0);
  EXPECT_EQ(trajectory.locate(9.0, tau), 1u);
  EXPECT_DOUBLE_EQ(tau, 1.25);
  // Beyond the end the clamped value holds, the extended one continues the last piece.
  EXPECT_EQ(trajectory.position(9.0), trajectory.position(1.75));
  EXPECT_NE(trajectory.derivative_extended(1.80, 0), trajectory.position(1.75));
  const Eigen::Vector3d slope = (trajectory.derivative_extended(1.75 + 1e-6, 0) -
                                 trajectory.derivative_extended(1.75 - 1e-6, 0)) / 2e-6;
  EXPECT_LT((slope - trajectory.derivative(1.75, 1)).norm(), 1e-6);
}

TEST(PayloadTrajectory, RejectsBadPieces) {
  PolynomialPiece piece;
  piece.duration = 1.0;
  piece.coefficients = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, 5);
  EXPECT_THROW(PayloadTrajectory({piece}), std::invalid_argument);  // degree 4
  piece.coefficients = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, 8);
  piece.duration = 0.0;
  EXPECT_THROW(PayloadTrajectory({piece}), std::invalid_argument);
  piece.duration = 1.0;
  piece.coefficients(2, 3) = std::nan("");
  EXPECT_THROW(PayloadTrajectory({piece}), std::invalid_argument);
}

TEST(TrajectoryFile, WritesAndReadsBackBitIdentical) {
  TrajectoryFile file;
  file.scenario = "gap-017";
  file.backend = "lbfgs";
  file.trajectory = two_pieces();
  file.yaw.value = 0.3;
  file.stats = {{"time_ms.total", 12.3}, {"time_ms.frontend", 2.1}, {"iterations", 143}, {"cost", 1.0 / 3.0}};
  file.vehicle = {{"cable_length", 1.0}, {"quad_radius", 0.18}, {"payload_mass", 0.1 + 0.183}};
  const std::string path = ::testing::TempDir() + "/trajectory_roundtrip.json";
  write_trajectory_file(path, file);
  const TrajectoryFile back = read_trajectory_file(path);
  EXPECT_EQ(back.status, "ok");
  EXPECT_EQ(back.scenario, "gap-017");
  EXPECT_EQ(back.backend, "lbfgs");
  EXPECT_EQ(back.yaw.value, 0.3);
  EXPECT_EQ(back.stats, file.stats);
  EXPECT_EQ(back.vehicle, file.vehicle);
  ASSERT_EQ(back.trajectory.pieces().size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.trajectory.pieces()[i].duration, file.trajectory.pieces()[i].duration);
    EXPECT_EQ(back.trajectory.pieces()[i].coefficients, file.trajectory.pieces()[i].coefficients);
  }
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp." + std::to_string(::getpid())));
}

TEST(TrajectoryFile, ReadsTheSpecExample) {
  const std::string text = R"({
    "format": "autotrans-trajectory/1", "status": "ok", "reason": "", "scenario": "gap-017",
    "backend": "lbfgs",
    "pieces": [{"duration": 0.84, "coeffs": [[0.0, 0.0, 0.0, 0.0, 0.51, -0.33, 0.07, -0.005],
                                             [0.0, 0.0, 0.0, 0.0, 0.00, 0.00, 0.00, 0.000],
                                             [1.0, 0.0, 0.0, 0.0, 0.02, -0.01, 0.00, 0.000]]}],
    "yaw": {"mode": "constant", "value": 0.0},
    "stats": {"time_ms": {"total": 12.3, "frontend": 2.1, "backend": 10.2}, "iterations": 143,
              "pieces": 6, "cost": 1234.5, "note": "extra keys are ignored"}})";
  const TrajectoryFile file = parse_trajectory(text, "example.json");
  EXPECT_DOUBLE_EQ(file.trajectory.duration(), 0.84);
  EXPECT_DOUBLE_EQ(file.trajectory.position(0.0).z(), 1.0);
  EXPECT_DOUBLE_EQ(file.stats.at("time_ms.backend"), 10.2);
  EXPECT_EQ(file.stats.count("note"), 0u);
  EXPECT_TRUE(file.vehicle.empty());  // a file without the vehicle object stays readable
}

// Each bad file names the field that is wrong.
TEST(TrajectoryFile, BadInputNamesTheField) {
  const auto field_of = [](const std::string& text) {
    try {
      parse_trajectory(text, "bad.json");
    } catch (const TrajectoryError& error) {
      EXPECT_NE(std::string(error.what()).find("bad.json"), std::string::npos) << error.what();
      return error.field();
    }
    return std::string("(no error)");
  };
  const std::string piece = R"({"duration": 1, "coeffs": [[0,0,0,0,0,0],[0,0,0,0,0,0],[0,0,0,0,0,0]]})";
  EXPECT_EQ(field_of(R"({"format": "autotrans-trajectory/2", "status": "ok", "pieces": [)" + piece + "]}"), "format");
  EXPECT_EQ(field_of(R"({"format": "autotrans-trajectory/1", "pieces": [)" + piece + "]}"), "status");
  EXPECT_EQ(field_of(R"({"format": "autotrans-trajectory/1", "status": "ok", "pieces": []})"), "pieces");
  EXPECT_EQ(field_of(R"({"format": "autotrans-trajectory/1", "status": "ok", "pieces": [{"duration": -1,
      "coeffs": [[0,0,0,0,0,0],[0,0,0,0,0,0],[0,0,0,0,0,0]]}]})"), "pieces[0].duration");
  EXPECT_EQ(field_of(R"({"format": "autotrans-trajectory/1", "status": "ok", "pieces": [{"duration": 1,
      "coeffs": [[0,0,0,0,0,0],[0,0,0,"x",0,0],[0,0,0,0,0,0]]}]})"), "pieces[0].coeffs[1][3]");
  EXPECT_EQ(field_of(R"({"format": "autotrans-trajectory/1", "status": "ok", "pieces": [{"duration": 1,
      "coeffs": [[0,0,0,0,0],[0,0,0,0,0],[0,0,0,0,0]]}]})"), "pieces[0].coeffs[0]");
  EXPECT_EQ(field_of(R"({"format": "autotrans-trajectory/1", "status": "ok", "pieces": [)" + piece + "," +
                     R"({"duration": 1, "coeffs": [[0,0,0,0,0,0,0],[0,0,0,0,0,0,0],[0,0,0,0,0,0,0]]}]})"),
            "pieces[1].coeffs[0]");
  EXPECT_EQ(field_of(R"({"format": "autotrans-trajectory/1", "status": "ok", "pieces": [)" + piece +
                     R"(], "yaw": {"mode": "tangent", "value": 0}})"), "yaw.mode");
  EXPECT_EQ(field_of("{\"format\": "), "");
  EXPECT_EQ(field_of(R"({"format": "autotrans-trajectory/1", "status": "ok", "pieces": [)" + piece +
                     R"(], "vehicle": [1, 2]})"), "vehicle");
  EXPECT_EQ(field_of(R"({"format": "autotrans-trajectory/1", "status": "ok", "pieces": [)" + piece +
                     R"(], "vehicle": {"cable_length": "long"}})"), "vehicle.cable_length");
}

// Found by tests/fuzz (fuzz_trajectory_json): a number beyond the range of a double made
// the JSON library throw out_of_range, which escaped as another exception than TrajectoryError.
TEST(TrajectoryFile, ANumberBeyondTheRangeOfADoubleIsATrajectoryError) {
  EXPECT_THROW(parse_trajectory(R"({"format": "autotrans-trajectory/1", "status": "ok", "pieces": [{"duration": 1e999,
      "coeffs": [[0,0,0,0,0,0],[0,0,0,0,0,0],[0,0,0,0,0,0]]}]})", "huge.json"), TrajectoryError);
  EXPECT_THROW(parse_trajectory(R"({"b": 8888888888888888888E88888888})", "huge.json"), TrajectoryError);
}

TEST(TrajectoryFile, AFailedWriteLeavesTheOldFileIntact) {
  const std::string path = ::testing::TempDir() + "/trajectory_intact.json";
  TrajectoryFile good;
  good.trajectory = two_pieces();
  write_trajectory_file(path, good);
  TrajectoryFile bad = good;
  bad.stats["cost"] = std::nan("");
  EXPECT_THROW(write_trajectory_file(path, bad), std::invalid_argument);
  EXPECT_EQ(read_trajectory_file(path).trajectory.pieces().size(), 2u);
  EXPECT_THROW(write_trajectory_file("/nonexistent-dir/x.json", good), TrajectoryError);
}

}  // namespace
}  // namespace autotrans::planner

// Found by fuzz_trajectory_json: a stats key with a dot of its own (".o!t") was read as
// the dotted name ".o!t" and written back as {"": {"o!t": ...}}, not a round trip. Such
// keys (and empty ones) are ignored as unknown stats; the nested ones still read.
TEST(TrajectoryFile, AStatsKeyWithADotIsIgnoredSoTheFileWritesBackTheSame) {
  using namespace autotrans::planner;
  const TrajectoryFile file = parse_trajectory(
      R"({"format": "autotrans-trajectory/1", "status": "failed", "reason": "r", "pieces": [],
          "stats": {".o!t": 3.25, "": 1.0, "a.b": 2.0, "time_ms": {"total": 12.5}, "iterations": 143}})",
      "stats.json");
  EXPECT_EQ(file.stats.size(), 2u);
  EXPECT_EQ(file.stats.at("time_ms.total"), 12.5);
  EXPECT_EQ(file.stats.at("iterations"), 143.0);
  const std::string formatted = format_trajectory(file);
  EXPECT_EQ(format_trajectory(parse_trajectory(formatted, "again.json")), formatted);
}
