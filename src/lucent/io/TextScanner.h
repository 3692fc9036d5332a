#pragma once
// Line and field scanning over mapped text, for the ASCII readers (PCD ascii, PTS, PTX,
// XYZ, SPBR ascii). Numbers go through std::from_chars: no locale, no allocation, no
// iostream, and several hundred MB/s.
#include <algorithm>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <system_error>

namespace lucent::io {

class TextScanner {
public:
    explicit TextScanner(std::span<const std::uint8_t> bytes)
        : text_(reinterpret_cast<const char*>(bytes.data()), bytes.size()) {}
    explicit TextScanner(std::string_view text) : text_(text) {}

    bool AtEnd() const { return pos_ >= text_.size(); }
    std::size_t Offset() const { return pos_; }
    std::size_t LineNumber() const { return line_; }  // 1-based number of the last line read
    std::size_t Size() const { return text_.size(); }

    // The next line without its "\n" or "\r\n"; false at the end.
    bool NextLine(std::string_view& line) {
        if (pos_ >= text_.size()) return false;
        const std::size_t end = text_.find('\n', pos_);
        const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
        line = text_.substr(pos_, stop - pos_);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        pos_ = stop == text_.size() ? stop : stop + 1;
        ++line_;
        return true;
    }

    // Goes back to a position Offset() and LineNumber() returned earlier.
    void Seek(std::size_t offset, std::size_t lineNumber) { pos_ = offset, line_ = lineNumber; }

    // What follows the current position (e.g. the binary block after a PCD header).
    std::string_view Rest() const { return text_.substr(pos_); }

private:
    std::string_view text_;
    std::size_t pos_ = 0;
    std::size_t line_ = 0;
};

constexpr bool IsFieldSeparator(char c) { return c == ' ' || c == '\t' || c == ',' || c == ';' || c == '\r'; }

// Splits `line` into at most `max` fields separated by blanks, tabs, commas or
// semicolons; returns how many there were (counting past `max`). A field in double
// quotes, as CSV writers put column names ("X","M3C2 distance"), may hold separators;
// the quotes are not part of the field (a doubled "" inside stays as it is).
inline std::size_t SplitFields(std::string_view line, std::string_view* fields, std::size_t max) {
    std::size_t count = 0, i = 0;
    const std::size_t n = line.size();
    while (true) {
        while (i < n && IsFieldSeparator(line[i])) ++i;
        if (i >= n) break;
        std::size_t start = i, stop;
        if (line[i] == '"') {
            start = ++i;
            while (i < n && !(line[i] == '"' && (i + 1 >= n || line[i + 1] != '"'))) i += line[i] == '"' ? 2 : 1;
            stop = std::min(i, n);
            i = std::min(i + 1, n);  // past the closing quote
        } else {
            while (i < n && !IsFieldSeparator(line[i])) ++i;
            stop = i;
        }
        if (count < max) fields[count] = line.substr(start, stop - start);
        ++count;
    }
    return count;
}

// Parses a whole field as a number ("nan" and "inf" included); false if any of it is not.
template <class T>
inline bool ParseNumber(std::string_view field, T& value) {
    const char* first = field.data();
    const char* last = field.data() + field.size();
    if (first != last && *first == '+') ++first;  // from_chars rejects a leading '+'
    const auto [end, ec] = std::from_chars(first, last, value);
    return ec == std::errc() && end == last;
}

inline std::string_view Trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
    return s;
}

}  // namespace lucent::io
