#include "motobalance/core/lapack_library.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <system_error>

namespace motobalance {
namespace {

// The object that defines `symbol`, by the dynamic linker's own lookup (the one the program's
// calls take), with links resolved.
std::string provider_of(const char* symbol) {
  void* address = dlsym(RTLD_DEFAULT, symbol);
  Dl_info info{};
  if (address == nullptr || dladdr(address, &info) == 0 || info.dli_fname == nullptr) return {};
  std::error_code ec;
  const std::filesystem::path resolved = std::filesystem::canonical(info.dli_fname, ec);
  return ec ? std::string(info.dli_fname) : resolved.string();
}

}  // namespace

std::string lapack_library() { return provider_of("dgees_"); }
std::string blas_library() { return provider_of("dgemm_"); }

}  // namespace motobalance
