#pragma once

namespace murmur::testing {

/// A pair of DDS domain ids (sim, team = sim + 1) that no other test process on this machine
/// holds: reserved with an flock on /tmp/murmur-test-domain-<id>.lock for the lifetime of the
/// object, so parallel test runs never cross-talk.
class TestDomains {
 public:
  TestDomains();
  ~TestDomains();
  TestDomains(const TestDomains&) = delete;
  TestDomains& operator=(const TestDomains&) = delete;

  int sim() const { return sim_; }
  int team() const { return sim_ + 1; }

 private:
  int sim_ = -1;
  int fd_ = -1;
};

}  // namespace murmur::testing
