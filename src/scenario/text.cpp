// Scenario text: the byte-level pre-scan and the toml++ parse (docs/scenarios.md "File format").
//
// The Debian toml++ 3.3 parser has defects on some malformed inputs: a table header whose key
// does not start with a key character ("[!", "[[=", "[[[1]]]") trips an internal assertion, and a
// non-ASCII code point outside a string (bytes EF BA BF) reaches an "unreachable" branch of its
// Unicode tables (undefined behaviour in a release build). The scenario format is ASCII outside
// strings and comments, so the pre-scan rejects those inputs with a clear message before toml++
// ever sees them; fuzz/ checks that what remains cannot crash the parser.
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <vector>

#include "internal.hpp"

namespace quadsmc::scenario {
namespace detail {
namespace {

constexpr std::size_t kMaxScenarioBytes = 1u << 20;  // scenario files are a few kB
constexpr std::size_t kMaxNesting = 64;  // toml++ allows 256; scenario values nest 2 deep

bool IsBareKeyChar(unsigned char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

class Scanner {
 public:
  explicit Scanner(std::string_view text) : text_(text) {}

  std::optional<ScanProblem> Run() {
    if (text_.size() >= 3 && text_.substr(0, 3) == "\xEF\xBB\xBF")
      return Problem(
          "the file starts with a UTF-8 byte-order mark; save it without one "
          "(scenario files are ASCII outside strings and comments)");
    while (pos_ < text_.size()) {
      const unsigned char c = Peek();
      if (c == '\n') {
        Advance();
        NewLine();
        continue;
      }
      if (c >= 0x80)
        return Problem("non-ASCII byte 0x" + Hex(c) +
                       " outside a string or comment (scenario files are ASCII there)");
      if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7F)
        return Problem("control character 0x" + Hex(c) + " outside a string");
      if (bare_ != Bare::kNone) {  // inside a bare key or a bare value (number, bool, date)
        const bool ends = bare_ == Bare::kKey ? !IsBareKeyChar(c) : IsValueTerminator(c);
        if (!ends) {
          Advance();
          continue;
        }
        bare_ = Bare::kNone;
      }
      if (c == ' ' || c == '\t' || c == '\r') {
        Advance();
        continue;
      }
      if (c == '#') {
        SkipComment();
        continue;
      }
      const bool start = AtTokenStart();
      const bool header_start = line_start_ && open_.empty() && !in_header_;
      line_start_ = false;
      if ((c == '"' || c == '\'') && start) {
        if (auto p = SkipString(c)) return p;
        last_ = 'b';
      } else if (c == '[' && start) {
        if (header_start) {
          if (auto p = CheckHeader()) return p;
        } else {
          if (!in_header_) {
            if (open_.size() >= kMaxNesting) return Problem("values nested too deeply");
            open_.push_back('[');
          }
          Advance();
        }
        last_ = '[';
      } else if (c == '{' && start && !in_header_) {
        if (open_.size() >= kMaxNesting) return Problem("values nested too deeply");
        open_.push_back('{');
        Advance();
        last_ = '{';
      } else if (c == ']') {
        if (!in_header_ && !open_.empty() && open_.back() == '[') open_.pop_back();
        Advance();
        last_ = ']';
      } else if (c == '}') {
        // toml++ 3.3 asserts on a '}' where an array expects a value ("[}", "[1, }").
        if (!in_header_ && !open_.empty() && open_.back() == '[')
          return Problem("unexpected '}' inside an array");
        if (!in_header_ && !open_.empty()) open_.pop_back();
        Advance();
        last_ = '}';
      } else if (c == ',' || c == '=' || (c == '.' && KeyContext())) {
        Advance();
        last_ = static_cast<char>(c);
      } else {
        // The first character of a bare token, or junk toml++ rejects: either way the bytes up
        // to the token's end are not a string, whatever quotes they contain ("1e\"...").
        if (start && (!KeyContext() || IsBareKeyChar(c)))
          bare_ = KeyContext() ? Bare::kKey : Bare::kValue;
        Advance();
        last_ = 'b';
      }
    }
    return std::nullopt;
  }

 private:
  enum class Bare { kNone, kKey, kValue };

  static bool IsValueTerminator(unsigned char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == ']' || c == '}' || c == ',' ||
           c == '#';
  }
  // Where toml++ starts a token (a key, a value, a string, an array or inline table): after
  // '=', '[', ',', '{', '.' or at the start of a line. Elsewhere a quote or bracket is part of
  // a bare token whose bytes toml++ classifies with Unicode tables, so they must stay ASCII.
  bool AtTokenStart() const {
    return last_ == '\n' || last_ == '=' || last_ == '[' || last_ == ',' || last_ == '{' ||
           last_ == '.';
  }
  // A key is expected (rather than a value): at a line start, in a table header, after '{', '.'
  // or a ',' inside an inline table.
  bool KeyContext() const {
    if (in_header_) return true;
    if (last_ == '=') return false;
    if ((last_ == '[' || last_ == ',') && !open_.empty() && open_.back() == '[') return false;
    return true;
  }

  unsigned char Peek(std::size_t ahead = 0) const {
    return pos_ + ahead < text_.size() ? static_cast<unsigned char>(text_[pos_ + ahead]) : 0;
  }
  bool AtEnd(std::size_t ahead = 0) const { return pos_ + ahead >= text_.size(); }
  void Advance() {
    ++pos_;
    ++column_;
  }
  void NewLine() {
    ++line_;
    column_ = 1;
    line_start_ = open_.empty();
    last_ = '\n';
    bare_ = Bare::kNone;
    in_header_ = false;
  }
  static std::string Hex(unsigned char c) {
    static constexpr char kDigits[] = "0123456789ABCDEF";
    return {kDigits[c >> 4], kDigits[c & 15]};
  }
  ScanProblem Problem(std::string message) const {
    return {pos_, line_, column_, std::move(message)};
  }

  void SkipComment() {
    while (!AtEnd() && Peek() != '\n') Advance();
  }

  // A string from its opening quote to its closing one (or the end of the line for an
  // unterminated single-line string: toml++ reports that). Bytes inside are not restricted.
  std::optional<ScanProblem> SkipString(unsigned char quote) {
    const bool multi = Peek(1) == quote && Peek(2) == quote;
    const bool escapes = quote == '"';
    for (int i = 0; i < (multi ? 3 : 1); ++i) Advance();
    while (!AtEnd()) {
      const unsigned char c = Peek();
      if (escapes && c == '\\') {
        // toml++ 3.3 classifies the code point after a backslash (and, after a line-ending
        // backslash, the first one of the next line) with Unicode tables that reach undefined
        // behaviour for some non-ASCII code points: escapes are ASCII, so reject those bytes.
        Advance();
        if (AtEnd()) break;
        if (Peek() >= 0x80)
          return Problem("non-ASCII byte 0x" + Hex(Peek()) + " after a backslash");
        if (multi && (Peek() == ' ' || Peek() == '\t' || Peek() == '\r' || Peek() == '\n')) {
          while (!AtEnd() &&
                 (Peek() == ' ' || Peek() == '\t' || Peek() == '\r' || Peek() == '\n')) {
            if (Peek() == '\n') {
              Advance();
              NewLineInString();
            } else {
              Advance();
            }
          }
          if (!AtEnd() && Peek() >= 0x80)
            return Problem("non-ASCII byte 0x" + Hex(Peek()) +
                           " right after a line-ending backslash (start the line with ASCII)");
          continue;
        }
        if (Peek() == '\n') {
          Advance();
          NewLineInString();
        } else {
          Advance();
        }
        continue;
      }
      if (c == '\n') {
        if (!multi) return std::nullopt;  // unterminated: the main loop sees the newline
        Advance();
        NewLineInString();
        continue;
      }
      if (c == quote) {
        if (!multi) {
          Advance();
          return std::nullopt;
        }
        if (Peek(1) == quote && Peek(2) == quote) {
          for (int i = 0; i < 3; ++i) Advance();
          // Up to two more quotes belong to the content ("""a"""" ends with a quote).
          for (int i = 0; i < 2 && Peek() == quote; ++i) Advance();
          return std::nullopt;
        }
      }
      Advance();
    }
    return std::nullopt;
  }
  void NewLineInString() {
    ++line_;
    column_ = 1;
  }

  // "[" or "[[" at the start of a statement, then blanks, then a key character, a quote or "]".
  std::optional<ScanProblem> CheckHeader() {
    in_header_ = true;
    Advance();
    bool blank = false;
    while (Peek() == ' ' || Peek() == '\t') {
      Advance();
      blank = true;
    }
    if (!blank && Peek() == '[') {
      Advance();
      while (Peek() == ' ' || Peek() == '\t') Advance();
    }
    if (AtEnd()) return std::nullopt;
    const unsigned char c = Peek();
    if (IsBareKeyChar(c) || c == '"' || c == '\'' || c == ']' || (blank && c == '['))
      return std::nullopt;
    if (c >= 0x80)
      return Problem("non-ASCII byte 0x" + Hex(c) +
                     " in a table header (scenario files are ASCII outside strings)");
    return Problem(
        "malformed table header: expected a table name (letters, digits, '_', '-' or "
        "a quoted name) after '[', saw '" +
        (c >= 0x20 && c < 0x7F ? std::string(1, static_cast<char>(c)) : "0x" + Hex(c)) + "'");
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  std::uint32_t line_ = 1, column_ = 1;
  bool line_start_ = true;
  bool in_header_ = false;
  char last_ = '\n';  // last structural character ('b': inside or after a token)
  Bare bare_ = Bare::kNone;
  std::vector<char> open_;  // the '[' of array values and '{' of inline tables still open
};

}  // namespace

std::optional<ScanProblem> PreScan(std::string_view text) { return Scanner(text).Run(); }

}  // namespace detail

toml::table ParseScenarioText(std::string_view text, std::string_view source_name) {
  const std::string source(source_name);
  auto fail = [&](std::uint32_t line, std::uint32_t column, const std::string& what) {
    std::string msg = source;
    if (source.rfind("--set", 0) == 0) {
      msg = "(" + source + "): error: " + what;
    } else {
      if (line > 0) msg += ":" + std::to_string(line) + ":" + std::to_string(column);
      msg += ": error: " + what;
    }
    return ScenarioError(msg, source, line, column, "", "", "");
  };
  if (text.size() > detail::kMaxScenarioBytes)
    throw fail(0, 0,
               "the file is " + std::to_string(text.size()) +
                   " bytes; scenario files are limited to " +
                   std::to_string(detail::kMaxScenarioBytes) + " bytes");
  if (auto problem = detail::PreScan(text))
    throw fail(problem->line, problem->column, problem->message);
  try {
    return toml::parse(text, std::string_view(source));
  } catch (const toml::parse_error& e) {
    throw fail(e.source().begin.line, e.source().begin.column,
               "malformed TOML: " + std::string(e.description()));
  }
}

toml::table ReadScenarioFile(const std::filesystem::path& path) {
  const std::string name = path.string();
  auto too_large = [&](const std::string& size) {
    return ScenarioError(name + ": error: the file is " + size +
                             " bytes; scenario files are limited to " +
                             std::to_string(detail::kMaxScenarioBytes) + " bytes",
                         name, 0, 0, "", "", "");
  };
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (std::filesystem::is_directory(status))
    throw ScenarioError(name + ": error: cannot read scenario file: it is a directory", name, 0, 0,
                        "", "", "");
  // The size is refused before a byte is read, so a huge file costs no memory or time.
  if (std::filesystem::is_regular_file(status)) {
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (!ec && size > detail::kMaxScenarioBytes) throw too_large(std::to_string(size));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ScenarioError(name + ": error: cannot read scenario file: " + std::strerror(err), name, 0,
                        0, "", "", "");
  }
  // Read at most one byte past the limit: a file that grows, a pipe or a device has no size to
  // check first.
  std::string text(detail::kMaxScenarioBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad())
    throw ScenarioError(name + ": error: cannot read scenario file (I/O error)", name, 0, 0, "", "",
                        "");
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > detail::kMaxScenarioBytes)
    throw too_large("more than " + std::to_string(detail::kMaxScenarioBytes));
  return ParseScenarioText(text, name);
}

}  // namespace quadsmc::scenario
