// A GoogleTest fixture for tests that write files: a fresh folder per test under the system's
// temporary directory (named after the test and the process, so parallel ctest runs do not meet),
// removed afterwards, with PCL's console quieted (its readers and writers log the bad files these
// tests make on purpose).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include <unistd.h>

#include <pcl/console/print.h>

namespace plane_ground::test {

/// Runs `call`, which must throw std::runtime_error whose message names `file` and says
/// `problem`; returns the message (empty when nothing was thrown), for checks of its form.
template <typename Call>
std::string expect_error(Call&& call, const std::string& file, const std::string& problem) {
  try {
    call();
    ADD_FAILURE() << file << ": no error (expected '" << problem << "')";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file), std::string::npos) << "'" << what << "' does not name " << file;
    EXPECT_NE(what.find(problem), std::string::npos) << "'" << what << "' does not say " << problem;
    return what;
  }
  return {};
}

class ScratchDirTest : public ::testing::Test {
 protected:
  /// `prefix` names the folders of one test file: <tmp>/<prefix>_<pid>_<test name>.
  explicit ScratchDirTest(const char* prefix) : prefix_(prefix) {}

  void SetUp() override {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           (prefix_ + "_" + std::to_string(::getpid()) + "_" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    pcl::console::setVerbosityLevel(pcl::console::L_INFO);
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }

  /// The path of `name` in the test's folder.
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  /// Writes `bytes` to `name` in the test's folder; returns its path.
  std::string write(const std::string& name, const std::string& bytes) const {
    std::ofstream(path(name), std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return path(name);
  }

  std::filesystem::path dir_;

 private:
  std::string prefix_;
};

}  // namespace plane_ground::test
