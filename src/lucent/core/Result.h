#pragma once
// Result<T>: a value or a one-line error message, with the interface of C++23's
// std::expected (has_value, value, error, operator*, operator->). Failures that the
// input can cause are returned as Result; Lucent throws nothing itself.
// Stable API: Result, Fail, LUCENT_TRY.
#include <string>
#include <utility>
#include <variant>

#include "lucent/core/Check.h"

namespace lucent {

// An error message: one line, "path[:line]: problem", lower case, no trailing period.
struct Error {
    std::string message;
};

// Builds an Error; returning it converts to any Result<T>.
inline Error Fail(std::string message) { return Error{std::move(message)}; }

template <class T>
class [[nodiscard]] Result {
public:
    Result(T value) : state_(std::move(value)) {}
    Result(Error error) : state_(std::move(error)) {}

    bool has_value() const { return state_.index() == 0; }
    explicit operator bool() const { return has_value(); }

    T& value() & { LUCENT_CHECK(has_value()); return std::get<0>(state_); }
    const T& value() const& { LUCENT_CHECK(has_value()); return std::get<0>(state_); }
    T&& value() && { LUCENT_CHECK(has_value()); return std::get<0>(std::move(state_)); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }
    T&& operator*() && { return std::move(*this).value(); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }

    const std::string& error() const { LUCENT_CHECK(!has_value()); return std::get<1>(state_).message; }

private:
    std::variant<T, Error> state_;
};

template <>
class [[nodiscard]] Result<void> {
public:
    Result() = default;
    Result(Error error) : error_(std::move(error.message)), failed_(true) {}

    bool has_value() const { return !failed_; }
    explicit operator bool() const { return has_value(); }
    const std::string& error() const { LUCENT_CHECK(failed_); return error_; }

private:
    std::string error_;
    bool failed_ = false;
};

}  // namespace lucent

// Propagates a failed Result<...> out of the enclosing function returning Result<...>.
#define LUCENT_TRY(expr)                                              \
    do {                                                              \
        if (auto lucentTryResult_ = (expr); !lucentTryResult_)        \
            return ::lucent::Fail(lucentTryResult_.error());          \
    } while (0)
