// The doctest main of every bikesim_add_test executable, with run-time skips (skip.hpp).
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include "skip.hpp"

namespace bikesim::test {

int& skipped_test_cases() {
  static int n = 0;
  return n;
}

namespace {

int g_cases_run = 0;  // test cases that passed the filters (from test_run_end)

struct RunCounter : doctest::IReporter {
  explicit RunCounter(const doctest::ContextOptions&) {}
  void report_query(const doctest::QueryData&) override {}
  void test_run_start() override {}
  void test_run_end(const doctest::TestRunStats& s) override {
    g_cases_run = static_cast<int>(s.numTestCasesPassingFilters);
  }
  void test_case_start(const doctest::TestCaseData&) override {}
  void test_case_reenter(const doctest::TestCaseData&) override {}
  void test_case_end(const doctest::CurrentTestCaseStats&) override {}
  void test_case_exception(const doctest::TestCaseException&) override {}
  void subcase_start(const doctest::SubcaseSignature&) override {}
  void subcase_end() override {}
  void log_assert(const doctest::AssertData&) override {}
  void log_message(const doctest::MessageData&) override {}
  void test_case_skipped(const doctest::TestCaseData&) override {}
};

}  // namespace
}  // namespace bikesim::test

DOCTEST_REGISTER_LISTENER("bikesim-run-counter", 1, bikesim::test::RunCounter);

int main(int argc, char** argv) {
  doctest::Context context(argc, argv);
  const int result = context.run();
  if (context.shouldExit()) return result;
  const int skipped = bikesim::test::skipped_test_cases();
  // Only when nothing else ran: a skip never hides a failure, nor a test case that did run.
  if (result == 0 && skipped > 0 && skipped == bikesim::test::g_cases_run)
    return bikesim::test::kSkipExitCode;
  return result;
}
