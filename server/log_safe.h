// Client-supplied strings (asset ids, versions, error messages that quote a request field)
// go into diagd's log only through LogSafe, so that no request can forge or split a log line.
#ifndef BEARINGDX_SERVER_LOG_SAFE_H_
#define BEARINGDX_SERVER_LOG_SAFE_H_

#include <cstddef>
#include <string>
#include <string_view>

namespace bdx {

// `s` with every byte outside printable ASCII written as \n, \r, \t or \xNN, and `"` and `\`
// escaped with a backslash; longer than `max_bytes` input bytes: cut there, marked
// "...(N bytes)". The result is one line that can stand inside double quotes.
std::string LogSafe(std::string_view s, size_t max_bytes = 256);

}  // namespace bdx

#endif  // BEARINGDX_SERVER_LOG_SAFE_H_
