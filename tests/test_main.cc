// GoogleTest main for every sagat test: a test fails if the library logs a warning or an error
// that the test did not expect (mujoco's fixture does the same).
#include <atomic>
#include <memory>
#include <mutex>

#include <gtest/gtest.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

namespace {

std::atomic<int> g_warnings{0};

class CountingSink : public spdlog::sinks::base_sink<std::mutex> {
 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    if (msg.level >= spdlog::level::warn) {
      ++g_warnings;
      ADD_FAILURE() << "unexpected log message: "
                    << std::string(msg.payload.data(), msg.payload.size());
    }
  }
  void flush_() override {}
};

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  auto logger = std::make_shared<spdlog::logger>("sagat", std::make_shared<CountingSink>());
  logger->set_level(spdlog::level::info);
  spdlog::set_default_logger(logger);
  return RUN_ALL_TESTS();
}
