// QoS profiles: data sharing is allowed (AUTO) only with shared memory and outside
// lockstep, for writers and readers alike.
#include "autotrans/runtime/qos.hpp"

#include <gtest/gtest.h>

namespace autotrans::runtime {
namespace {

using eprosima::fastdds::dds::AUTO;
using eprosima::fastdds::dds::OFF;

TEST(Qos, DataSharingOnlyWithSharedMemoryAndOutsideLockstep) {
  for (QosProfile profile : {QosProfile::Sensor, QosProfile::Setpoint, QosProfile::Command, QosProfile::Latched, QosProfile::Status}) {
    EXPECT_EQ(writer_qos(profile, false, true).data_sharing().kind(), AUTO) << to_string(profile);
    EXPECT_EQ(reader_qos(profile, false, true).data_sharing().kind(), AUTO) << to_string(profile);
    EXPECT_EQ(writer_qos(profile, false, false).data_sharing().kind(), OFF) << to_string(profile);
    EXPECT_EQ(reader_qos(profile, false, false).data_sharing().kind(), OFF) << to_string(profile);
    EXPECT_EQ(writer_qos(profile, true, true).data_sharing().kind(), OFF) << to_string(profile);
    EXPECT_EQ(reader_qos(profile, true, true).data_sharing().kind(), OFF) << to_string(profile);
  }
  EXPECT_EQ(writer_qos(QosProfile::Lockstep, false, true).data_sharing().kind(), OFF);
  EXPECT_EQ(reader_qos(QosProfile::Lockstep, false, true).data_sharing().kind(), OFF);
}

// Setpoints are best effort outside lockstep (a newer one supersedes a lost one) and,
// like every profile, reliable and transient local in lockstep.
TEST(Qos, SetpointsAreBestEffortOutsideLockstep) {
  using eprosima::fastdds::dds::BEST_EFFORT_RELIABILITY_QOS;
  using eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
  EXPECT_EQ(writer_qos(QosProfile::Setpoint, false).reliability().kind, BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(reader_qos(QosProfile::Setpoint, false).reliability().kind, BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(reader_qos(QosProfile::Setpoint, false).history().depth, 1);
  EXPECT_EQ(writer_qos(QosProfile::Setpoint, true).reliability().kind, RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(reader_qos(QosProfile::Setpoint, true).reliability().kind, RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(qos_from_string("setpoint"), QosProfile::Setpoint);
}

}  // namespace
}  // namespace autotrans::runtime
