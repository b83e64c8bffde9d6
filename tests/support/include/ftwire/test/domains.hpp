#pragma once
/// @file DDS domain ids of the tests, in one place: every DDS test has its own, so parallel
/// ctest runs never talk to each other. Services and the demo default to other ids (0, 42).
namespace ftwire::test::domain {

inline constexpr int kDdsUnit = 101;             ///< tests/unit/dds (in-process)
inline constexpr int kDdsUnitLatched = 102;      ///< tests/unit/dds latched/command QoS
inline constexpr int kDdsUnitRequest = 103;      ///< tests/unit/dds request/reply
inline constexpr int kDdsUnitResend = 104;       ///< tests/unit/dds resent requests and RequestLog
inline constexpr int kRoundTrip = 110;           ///< tests/integration/dds every-message round trip
inline constexpr int kServiceBase = 111;         ///< tests/integration/dds service base process
inline constexpr int kDdsProfiles = 112;         ///< tests/integration/dds_profiles (XML profiles)
inline constexpr int kSim = 120;                 ///< tests/integration/sim
inline constexpr int kSensing = 121;             ///< tests/integration/sensing
inline constexpr int kShape = 122;               ///< tests/integration/shape
inline constexpr int kIdentify = 123;            ///< tests/integration/identify
inline constexpr int kArm = 124;                 ///< tests/integration/arm
inline constexpr int kPlan = 125;                ///< tests/integration/plan
inline constexpr int kIdentifyChain = 126;       ///< tests/integration/identify sim → sensing → identify
inline constexpr int kPlanGoalEncoder = 127;     ///< tests/integration/plan, ftwire-plan goal_encoder
inline constexpr int kE2e = 130;                 ///< tests/e2e demo
inline constexpr int kE2eControl = 131;          ///< tests/e2e experiment control
inline constexpr int kE2ePlan = 132;             ///< tests/e2e experiment plan (narrow passage)
inline constexpr int kE2eCalibrate = 133;        ///< tests/e2e calibrate
inline constexpr int kE2eCompose = 134;          ///< tests/e2e compose (docker-compose deployment)
inline constexpr int kE2eSoftWire = 135;         ///< tests/e2e soft-wire demo (2 mm wire)
inline constexpr int kLatencyBench = 140;        ///< tests/bench/latency (sensing → shape chain)
inline constexpr int kShapeAccuracyBench = 141;  ///< tests/bench/sensing shape accuracy / collision study
inline constexpr int kRecord = 145;  ///< tests/integration/record (ftwire record, sim → sensing → shape)
inline constexpr int kRecordCli = 146;      ///< tests/integration/record CLI checks (bad input, no peers)
inline constexpr int kSecurity = 150;       ///< tests/integration/security (secured sim, sensing, arm)
inline constexpr int kSecurityFiles = 151;  ///< tests/integration/security refused security files
inline constexpr int kLatencyBenchSecure = 152;  ///< tests/bench/latency with DDS Security
inline constexpr int kE2eSecure = 153;           ///< tests/e2e demo --secure
inline constexpr int kRos2Interop = 160;  ///< tests/integration/ros2_interop Cyclone peer, loopback only
inline constexpr int kRos2InteropDefault =
    161;                              ///< tests/integration/ros2_interop Cyclone peer, default transports
inline constexpr int kPoseArm = 163;  ///< tests/integration/ros2_interop PoseStamped arm driver + Cyclone arm
inline constexpr int kViewFoxglove = 165;  ///< tests/integration/view Foxglove client
inline constexpr int kViewClients = 166;   ///< tests/integration/view bad and stuck clients
inline constexpr int kViewPage = 167;      ///< tests/integration/view web page in Chromium
inline constexpr int kSoak = 170;          ///< tests/soak (sensing → shape at 1 kHz, RSS and latency)
inline constexpr int kE2eFaults = 175;     ///< tests/e2e experiment faults (kill every service)
inline constexpr int kMcapRecord =
    180;  ///< tests/integration/mcap ftwire record --mcap (sim → sensing → shape)
inline constexpr int kMcapReplay = 181;  ///< tests/integration/mcap ftwire replay → ftwire-shape
inline constexpr int kMcapCli = 182;     ///< tests/integration/mcap bad input, SIGTERM with no peers

}  // namespace ftwire::test::domain
