// service_make_test_db PATH [VERSION]: writes the service tests' database (tests/service_test_db.h)
// for tests that run outside a C++ fixture (the Python client test).
#include <filesystem>
#include <iostream>

#include "tests/service_test_db.h"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::cerr << "usage: service_make_test_db PATH [VERSION]\n";
    return 2;
  }
  std::error_code ec;
  std::filesystem::remove(argv[1], ec);  // a fresh file each run
  for (const char* suffix : {"-wal", "-shm"})
    std::filesystem::remove(std::string(argv[1]) + suffix, ec);
  bdx::Status s = bdx::testing::MakeTestDatabase(argv[1], argc == 3 ? argv[2] : "test-build-1");
  if (!s.ok()) {
    std::cerr << "service_make_test_db: " << s.ToString() << "\n";
    return 1;
  }
  return 0;
}
