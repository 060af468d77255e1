// Whether this test binary runs under AddressSanitizer, whose shadow memory
// makes resident-memory measurements meaningless.
#pragma once

namespace clvr::test {

/// True when built with -fsanitize=address (GCC or Clang).
constexpr bool underAddressSanitizer() {
#if defined(__SANITIZE_ADDRESS__)
  return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return true;
#else
  return false;
#endif
#else
  return false;
#endif
}

}  // namespace clvr::test
