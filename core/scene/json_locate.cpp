// SPDX-License-Identifier: MIT
//
// A forward-only JSON scanner over raw text: enough of a tokenizer to skip values, decode
// keys and follow a path. It trusts nothing: every read is bounds-checked and anything it
// does not understand ends the scan with "not found".
#include "scene/json_locate.h"

#include <algorithm>
#include <clocale>
#include <cmath>
#include <cstdlib>
#include <set>

namespace irt {

JsonPath JsonPath::key(std::string k) const {
    JsonPath p = *this;
    p.steps_.emplace_back(std::move(k));
    return p;
}

JsonPath JsonPath::index(std::size_t i) const {
    JsonPath p = *this;
    p.steps_.emplace_back(i);
    return p;
}

namespace {

bool isPlainKey(const std::string& k) {
    if (k.empty())
        return false;
    return std::all_of(k.begin(), k.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
               c == '_' || c == '-' || static_cast<unsigned char>(c) >= 0x80;
    });
}

std::string quoted(const std::string& k) {
    std::string s = "\"";
    for (char c : k) {
        if (c == '"' || c == '\\') {
            s += '\\';
            s += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            static const char* hex = "0123456789abcdef";
            s += "\\u00";
            s += hex[(c >> 4) & 0xf];
            s += hex[c & 0xf];
        } else {
            s += c;
        }
    }
    return s + "\"";
}

void appendUtf8(std::string* out, unsigned cp) {
    if (cp < 0x80) {
        *out += static_cast<char>(cp);
    } else if (cp < 0x800) {
        *out += static_cast<char>(0xC0 | (cp >> 6));
        *out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
        *out += static_cast<char>(0xE0 | (cp >> 12));
        *out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
        *out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
        *out += static_cast<char>(0xF0 | (cp >> 18));
        *out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
        *out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
        *out += static_cast<char>(0x80 | (cp & 0x3F));
    }
}

/// Cursor over the text. Every method returns false where the text is not what it expects.
class Scanner {
public:
    explicit Scanner(std::string_view text) : s_(text) {
        if (s_.substr(0, 3) == "\xEF\xBB\xBF")
            i_ = 3;  // nlohmann skips a UTF-8 BOM too
    }

    std::size_t pos() const { return i_; }
    void seek(std::size_t i) { i_ = i; }
    bool atEnd() const { return i_ >= s_.size(); }
    char peek() const { return atEnd() ? '\0' : s_[i_]; }
    void advance() { ++i_; }

    void skipSpace() {
        while (!atEnd() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r'))
            ++i_;
    }

    bool expect(char c) {
        skipSpace();
        if (peek() != c)
            return false;
        ++i_;
        return true;
    }

    /// Reads a string literal at the cursor; decodes it into *out unless out is null.
    bool readString(std::string* out) {
        if (peek() != '"')
            return false;
        ++i_;
        while (!atEnd()) {
            char c = s_[i_++];
            if (c == '"')
                return true;
            if (c != '\\') {
                if (out)
                    *out += c;
                continue;
            }
            if (atEnd())
                return false;
            char e = s_[i_++];
            switch (e) {
                case '"':
                case '\\':
                case '/':
                    if (out)
                        *out += e;
                    break;
                case 'b':
                    if (out)
                        *out += '\b';
                    break;
                case 'f':
                    if (out)
                        *out += '\f';
                    break;
                case 'n':
                    if (out)
                        *out += '\n';
                    break;
                case 'r':
                    if (out)
                        *out += '\r';
                    break;
                case 't':
                    if (out)
                        *out += '\t';
                    break;
                case 'u': {
                    unsigned cp = 0;
                    if (!readHex4(&cp))
                        return false;
                    if (cp >= 0xD800 && cp <= 0xDBFF && s_.substr(i_, 2) == "\\u") {
                        std::size_t save = i_;
                        i_ += 2;
                        unsigned lo = 0;
                        if (readHex4(&lo) && lo >= 0xDC00 && lo <= 0xDFFF)
                            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
                        else
                            i_ = save;
                    }
                    if (out)
                        appendUtf8(out, cp);
                    break;
                }
                default:
                    return false;
            }
        }
        return false;
    }

    /// Skips one value (of any kind) starting at the cursor, without recursion.
    bool skipValue() {
        skipSpace();
        char c = peek();
        if (c == '"')
            return readString(nullptr);
        if (c == '{' || c == '[') {
            std::size_t depth = 0;
            while (!atEnd()) {
                char d = s_[i_];
                if (d == '"') {
                    if (!readString(nullptr))
                        return false;
                    continue;
                }
                ++i_;
                if (d == '{' || d == '[') {
                    ++depth;
                } else if (d == '}' || d == ']') {
                    if (--depth == 0)
                        return true;
                }
            }
            return false;
        }
        std::size_t start = i_;
        while (!atEnd()) {
            char d = s_[i_];
            if (d == ',' || d == ']' || d == '}' || d == ' ' || d == '\t' || d == '\n' || d == '\r')
                break;
            ++i_;
        }
        return i_ > start;
    }

private:
    bool readHex4(unsigned* cp) {
        if (i_ + 4 > s_.size())
            return false;
        unsigned v = 0;
        for (int k = 0; k < 4; ++k) {
            char h = s_[i_++];
            v <<= 4;
            if (h >= '0' && h <= '9')
                v |= static_cast<unsigned>(h - '0');
            else if (h >= 'a' && h <= 'f')
                v |= static_cast<unsigned>(h - 'a' + 10);
            else if (h >= 'A' && h <= 'F')
                v |= static_cast<unsigned>(h - 'A' + 10);
            else
                return false;
        }
        *cp = v;
        return true;
    }

    std::string_view s_;
    std::size_t i_ = 0;
};

}  // namespace

std::string JsonPath::str() const {
    std::string s;
    for (const Step& step : steps_) {
        if (const auto* i = std::get_if<std::size_t>(&step)) {
            s += '[';
            s += std::to_string(*i);
            s += ']';
        } else {
            const std::string& k = std::get<std::string>(step);
            if (!isPlainKey(k)) {
                s += '[';
                s += quoted(k);
                s += ']';
            } else {
                if (!s.empty())
                    s += '.';
                s += k;
            }
        }
    }
    return s;
}

std::optional<JsonLocation> locateJsonPath(std::string_view text, const JsonPath& path) {
    Scanner sc(text);
    sc.skipSpace();
    if (sc.atEnd())
        return std::nullopt;
    JsonLocation loc;
    loc.valueOffset = sc.pos();
    for (const JsonPath::Step& step : path.steps()) {
        sc.seek(loc.valueOffset);
        if (const auto* wantedKey = std::get_if<std::string>(&step)) {
            if (!sc.expect('{'))
                return loc;
            std::optional<std::size_t> keyAt, valueAt;
            sc.skipSpace();
            if (sc.peek() != '}') {
                for (;;) {
                    sc.skipSpace();
                    std::size_t k = sc.pos();
                    std::string key;
                    if (!sc.readString(&key) || !sc.expect(':'))
                        return std::nullopt;
                    sc.skipSpace();
                    if (key == *wantedKey) {  // keep scanning: the last duplicate wins
                        keyAt = k;
                        valueAt = sc.pos();
                    }
                    if (!sc.skipValue())
                        return std::nullopt;
                    sc.skipSpace();
                    if (sc.peek() == ',') {
                        sc.advance();
                        continue;
                    }
                    if (sc.peek() == '}')
                        break;
                    return std::nullopt;
                }
            }
            if (!valueAt)
                return loc;
            loc.keyOffset = keyAt;
            loc.valueOffset = *valueAt;
        } else {
            std::size_t wantedIndex = std::get<std::size_t>(step);
            if (!sc.expect('['))
                return loc;
            sc.skipSpace();
            if (sc.peek() == ']')
                return loc;
            std::size_t n = 0;
            for (;;) {
                sc.skipSpace();
                if (n == wantedIndex)
                    break;
                if (!sc.skipValue())
                    return std::nullopt;
                sc.skipSpace();
                if (sc.peek() != ',')
                    return loc;  // fewer elements than wanted
                sc.advance();
                ++n;
            }
            loc.keyOffset.reset();
            loc.valueOffset = sc.pos();
        }
        ++loc.stepsFound;
    }
    return loc;
}

std::optional<DuplicateKey> findDuplicateKey(std::string_view text) {
    struct Frame {
        bool object = false;
        std::set<std::string> keys;
    };
    Scanner sc(text);
    std::vector<Frame> stack;
    std::vector<JsonPath::Step> path;  // the key or index of each open container's member
    enum class State { Value, Key, After } state = State::Value;

    auto pathOf = [&](const std::string& key) {
        JsonPath p;
        for (const JsonPath::Step& s : path) {
            if (const auto* i = std::get_if<std::size_t>(&s))
                p = p.index(*i);
            else
                p = p.key(std::get<std::string>(s));
        }
        return p.key(key);
    };

    for (;;) {
        sc.skipSpace();
        if (state == State::Value) {
            char c = sc.peek();
            if (c == '{') {
                sc.advance();
                stack.push_back({true, {}});
                sc.skipSpace();
                if (sc.peek() == '}') {
                    sc.advance();
                    stack.pop_back();
                    state = State::After;
                } else {
                    state = State::Key;
                }
            } else if (c == '[') {
                sc.advance();
                stack.push_back({false, {}});
                sc.skipSpace();
                if (sc.peek() == ']') {
                    sc.advance();
                    stack.pop_back();
                    state = State::After;
                } else {
                    path.emplace_back(std::size_t{0});
                }
            } else {
                if (!sc.skipValue())
                    return std::nullopt;
                state = State::After;
            }
        } else if (state == State::Key) {
            std::size_t at = sc.pos();
            std::string key;
            if (!sc.readString(&key) || !sc.expect(':'))
                return std::nullopt;
            if (!stack.back().keys.insert(key).second)
                return DuplicateKey{pathOf(key), at};
            path.emplace_back(std::move(key));
            state = State::Value;
        } else {
            if (stack.empty())
                return std::nullopt;
            Frame& top = stack.back();
            char c = sc.peek();
            if (c == ',') {
                sc.advance();
                if (top.object) {
                    path.pop_back();
                    state = State::Key;
                } else {
                    auto* i = std::get_if<std::size_t>(&path.back());
                    if (!i)
                        return std::nullopt;
                    ++*i;
                    state = State::Value;
                }
            } else if (c == (top.object ? '}' : ']')) {
                sc.advance();
                path.pop_back();
                stack.pop_back();
            } else {
                return std::nullopt;
            }
        }
    }
}

std::optional<std::size_t> findNestingBeyond(std::string_view text, int maxDepth) {
    Scanner sc(text);
    int depth = 0;
    while (!sc.atEnd()) {
        char c = sc.peek();
        if (c == '"') {
            if (!sc.readString(nullptr))
                return std::nullopt;
            continue;
        }
        if (c == '{' || c == '[') {
            if (++depth > maxDepth)
                return sc.pos();
        } else if (c == '}' || c == ']') {
            --depth;
        }
        sc.advance();
    }
    return std::nullopt;
}

std::optional<std::size_t> findOverflowingNumber(std::string_view text) {
    Scanner sc(text);
    const char point = *std::localeconv()->decimal_point;  // strtod's, as nlohmann does
    while (!sc.atEnd()) {
        char c = sc.peek();
        if (c == '"') {
            if (!sc.readString(nullptr))
                return std::nullopt;
            continue;
        }
        if (c != '-' && (c < '0' || c > '9')) {
            sc.advance();
            continue;
        }
        std::size_t start = sc.pos();
        std::string token;
        while (!sc.atEnd()) {
            char d = sc.peek();
            if (!((d >= '0' && d <= '9') || d == '-' || d == '+' || d == '.' || d == 'e' ||
                  d == 'E'))
                break;
            token += d == '.' ? point : d;
            sc.advance();
        }
        if (!std::isfinite(std::strtod(token.c_str(), nullptr)))
            return start;
    }
    return std::nullopt;
}

LineColumn lineColumnAt(std::string_view text, std::size_t offset) {
    offset = std::min(offset, text.size());
    LineColumn lc{1, 1};
    for (std::size_t i = 0; i < offset; ++i) {
        unsigned char c = static_cast<unsigned char>(text[i]);
        if (c == '\n') {
            ++lc.line;
            lc.column = 1;
        } else if ((c & 0xC0) != 0x80) {
            ++lc.column;
        }
    }
    return lc;
}

}  // namespace irt
