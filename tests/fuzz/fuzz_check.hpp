#pragma once
// What every harness shares: a failed property is a crash that libFuzzer
// (or the replay driver) reports with the input that caused it, and the
// error-message rule of docs/errors.md (a message names the function).

#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace sloop_fuzz {

[[noreturn]] inline void fail(const char* what, std::string_view detail = {}) {
    std::fprintf(stderr, "fuzz property violated: %s%s%.*s\n", what, detail.empty() ? "" : ": ",
                 static_cast<int>(detail.size()), detail.data());
    std::abort();
}

inline void require(bool ok, const char* what, std::string_view detail = {}) {
    if (!ok) fail(what, detail);
}

// An error message starts with the name of the function that raised it.
inline void require_named(std::string_view message, std::string_view who) {
    require(message.substr(0, who.size()) == who && message.size() > who.size() + 2,
            "an error message does not start with the function's name", message);
}

}  // namespace sloop_fuzz
