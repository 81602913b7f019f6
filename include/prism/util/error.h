// prism/util/error.h -- the two tiers of errors.
//
// prism::Error is for bad input (a file, a flag, a degenerate camera): it carries a message that
// says where and what is wrong, and it is what the CLI prints. PRISM_CHECK guards invariants of
// the code itself; a failed check is a bug in prism, never in the user's input.
#pragma once

#include <stdexcept>
#include <string>

namespace prism {

/// An error in the user's input. The message names the file, the place and the problem.
/// Control bytes in it (a NUL from a JSON string "a\u0000c", an escape sequence from a file
/// name) are written as \xNN, so the message is never cut short or garbles a terminal; line
/// breaks and tabs stay.
class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message) : std::runtime_error(printableMessage(message)) {}

    /// `message` with control bytes other than '\n' and '\t' written as \xNN.
    static std::string printableMessage(const std::string& message);
};

/// A request that cannot be carried out as asked, found before any work: a bad option value or
/// combination (an output with the wrong extension, two outputs naming one file). Shells report
/// it as a usage error (`prism`: exit status 2).
class UsageError : public Error {
public:
    using Error::Error;
};

[[noreturn]] void checkFailed(const char* expr, const char* file, int line);

}  // namespace prism

#define PRISM_CHECK(expr) ((expr) ? (void)0 : ::prism::checkFailed(#expr, __FILE__, __LINE__))
