// The test programs' entry point: GoogleTest's own, except for the exit status of a run in which a
// test skipped. CTest runs each test suite as one process (cmake/FednavTestSuites.cmake), and a
// suite in which any test skipped (its real recording is missing, say) exits with
// kSkippedExitCode, so that CTest lists the suite as skipped instead of passed.

#include <gtest/gtest.h>

namespace {

constexpr int kSkippedExitCode = 77;  // the SKIP_RETURN_CODE of every suite's CTest entry

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  const int status = RUN_ALL_TESTS();
  if (status != 0) return status;
  return testing::UnitTest::GetInstance()->skipped_test_count() > 0 ? kSkippedExitCode : 0;
}
