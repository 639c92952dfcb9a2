// What the radio carries (issue #9): a marker byte string placed in a map component (its sensor
// origins) is visible in a packet capture of an unsecured TEAM exchange on loopback and absent
// from the capture of the same exchange with DDS-Security on. Captures with dumpcap (tshark
// package) filtered on the test's TEAM domain ports; skips with the reason when capture is
// impossible (no dumpcap, no capture permission).
#include <gtest/gtest.h>

#include <signal.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "common/dds/typed_reader.h"
#include "common/dds/typed_writer.h"
#include "idl/map_deltaPubSubTypes.h"
#include "tests/security/pki_fixture.h"
#include "tests/support/test_domain.h"

namespace murmur::dds {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// 24 printable bytes = two origins of three floats (all finite: no byte >= 0x7F).
constexpr char kMarker[] = "MURMUR_CAPTURE_MARKER_24";
constexpr std::size_t kMarkerBytes = 24;
constexpr auto kTimeout = std::chrono::seconds(20);
constexpr int kSamples = 20;

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A dumpcap child process capturing UDP on loopback for one port range.
class Capture {
 public:
  Capture(const fs::path& dir, int first_port, int last_port) : file_(dir / "capture.pcapng"), log_(dir / "dumpcap.log") {
    const std::string filter = "udp portrange " + std::to_string(first_port) + "-" + std::to_string(last_port);
    pid_ = fork();
    if (pid_ == 0) {
      const int fd = ::open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        dup2(fd, 1);
        dup2(fd, 2);
      }
      execlp("dumpcap", "dumpcap", "-i", "lo", "-f", filter.c_str(), "-w", file_.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  ~Capture() { stop(); }
  Capture(const Capture&) = delete;
  Capture& operator=(const Capture&) = delete;

  /// Waits until dumpcap reports that it captures; the reason otherwise.
  std::optional<std::string> waitStarted() {
    if (pid_ < 0) return "fork failed";
    const auto deadline = Clock::now() + kTimeout;
    while (Clock::now() < deadline) {
      const std::string log = readFile(log_);
      if (log.find("Capturing on") != std::string::npos) {
        std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the filter is attached after the message
        return std::nullopt;
      }
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return "dumpcap exited: " + log;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return "dumpcap did not start capturing: " + readFile(log_);
  }
  /// Stops dumpcap and returns what it captured.
  std::string stop() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      int status = 0;
      waitpid(pid_, &status, 0);
      pid_ = -1;
    }
    return readFile(file_);
  }

 private:
  fs::path file_;
  fs::path log_;
  pid_t pid_ = -1;
};

msg::MapDelta markedDelta(std::uint32_t seq) {
  msg::MapDelta m;
  m.robot(1);
  m.seq(seq);
  float floats[6];
  std::memcpy(floats, kMarker, kMarkerBytes);
  for (int o = 0; o < 2; ++o) {
    msg::Vec3f origin;  // sensor origins of the delta's components
    origin.x(floats[3 * o]);
    origin.y(floats[3 * o + 1]);
    origin.z(floats[3 * o + 2]);
    m.origins().push_back(origin);
  }
  msg::GmmComponent c;
  c.counter(seq);
  c.support(10.0F);
  c.origin(1);
  m.added().push_back(c);
  return m;
}

struct RunResult {
  std::optional<std::string> skip;
  std::string capture;
  int received = 0;
};

/// robot_1 sends kSamples marked deltas to robot_2 on a fresh TEAM domain under capture.
RunResult exchange(bool secured) {
  testing::TempDir tmp;
  testing::TestDomains domains;
  DdsConfig config;
  config.sim_domain = domains.sim();
  config.team_domain = domains.team();
  if (secured) {
    if (!testing::runMakeCerts("--robots 2 --domain " + std::to_string(domains.team()) + " --out '" + (tmp.path() / "pki").string() + "'",
                               tmp.path() / "log"))
      return {"make-certs failed: " + readFile(tmp.path() / "log"), "", 0};
    config.security.enabled = true;
    config.security.certs_dir = (tmp.path() / "pki").string();
  }
  // Fast DDS ports of a domain: 7400 + 250 * id + 0..249 (discovery and user traffic).
  const int first_port = 7400 + 250 * domains.team();
  Capture capture(tmp.path(), first_port, first_port + 249);
  if (auto reason = capture.waitStarted()) return {"packet capture impossible here: " + *reason, "", 0};

  RunResult result;
  {
    DdsNode robot1(Domain::kTeam, config, "robot_1");
    DdsNode robot2(Domain::kTeam, config, "robot_2");
    TypedWriter<msg::MapDeltaPubSubType> writer(robot1, Topic::kMapDelta);
    TypedReader<msg::MapDeltaPubSubType> reader(robot2, Topic::kMapDelta, 256);
    const auto deadline = Clock::now() + kTimeout;
    while (writer.matchedReaders() == 0 && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    for (int i = 1; i <= kSamples; ++i) writer.write(markedDelta(static_cast<std::uint32_t>(i)));
    while (result.received < kSamples && Clock::now() < deadline) {
      result.received += static_cast<int>(reader.queue().drain().size());
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    writer.waitForAcknowledgments(2000);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let dumpcap write the last packets
  result.capture = capture.stop();
  return result;
}

bool containsMarker(const std::string& bytes) { return bytes.find(std::string(kMarker, kMarkerBytes)) != std::string::npos; }

TEST(Capture, MarkerIsOnTheWireWithoutSecurityAndHiddenWithIt) {
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;  // through UDP, as between robots
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  if (std::system("command -v dumpcap > /dev/null 2>&1") != 0) GTEST_SKIP() << "dumpcap not installed (apt-get install tshark)";

  const RunResult plain = exchange(false);
  if (plain.skip) GTEST_SKIP() << *plain.skip;
  ASSERT_EQ(plain.received, kSamples) << "the unsecured exchange did not complete";
  ASSERT_TRUE(containsMarker(plain.capture)) << "the marker is not in the unsecured capture (" << plain.capture.size()
                                             << " bytes): the capture does not see the TEAM traffic";

  const RunResult secured = exchange(true);
  if (secured.skip) GTEST_SKIP() << *secured.skip;
  ASSERT_EQ(secured.received, kSamples) << "the secured exchange did not complete";
  // The authentication handshake travels in clear (its plugin class id names it): there in the
  // secured capture only. (Comparing the captures' sizes instead failed under load: the
  // unsecured run's reliable repairs outweighed the handshake.)
  const std::string handshake = "DDS:Auth:PKI-DH";
  EXPECT_NE(secured.capture.find(handshake), std::string::npos) << "no authentication handshake in the secured capture";
  EXPECT_EQ(plain.capture.find(handshake), std::string::npos) << "an authentication handshake in the unsecured capture";
  EXPECT_FALSE(containsMarker(secured.capture)) << "the marker travelled in clear with DDS-Security on";
  RecordProperty("unsecured_capture_bytes", std::to_string(plain.capture.size()));
  RecordProperty("secured_capture_bytes", std::to_string(secured.capture.size()));
}

}  // namespace
}  // namespace murmur::dds
