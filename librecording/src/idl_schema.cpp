#include "swarm/recording/idl_schema.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cstdlib>
#include <limits>
#include <optional>

namespace swarm::recording::idl {

const std::string* Enum::name_of(std::int64_t value) const {
  for (const auto& [n, v] : values)
    if (v == value) return &n;
  return nullptr;
}

const Struct* Schema::find(std::string_view name) const {
  if (name.substr(0, 2) == "::") name.remove_prefix(2);
  const auto it = structs_.find(name);
  return it == structs_.end() ? nullptr : it->second.get();
}

std::vector<std::string> Schema::struct_names() const {
  std::vector<std::string> out;
  for (const auto& [n, s] : structs_) out.push_back(n);
  return out;
}

namespace {

struct Token {
  enum Kind { ident, number, punct, string, end } kind = end;
  std::string text;
  int line = 0;
};

std::vector<Token> lex(std::string_view s) {
  std::vector<Token> out;
  int line = 1;
  std::size_t i = 0;
  auto error = [&](const std::string& what) { return ParseError(fmt::format("line {}: {}", line, what)); };
  while (i < s.size()) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else if (s.substr(i, 2) == "//") {
      while (i < s.size() && s[i] != '\n') ++i;
    } else if (s.substr(i, 2) == "/*") {
      const std::size_t e = s.find("*/", i + 2);
      if (e == std::string_view::npos) throw error("a comment that never ends");
      for (std::size_t k = i; k < e; ++k) line += s[k] == '\n';
      i = e + 2;
    } else if (c == '#') {  // preprocessor lines (include guards, pragmas): nothing to decode
      while (i < s.size() && s[i] != '\n') ++i;
    } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      std::size_t e = i;
      while (e < s.size() && (std::isalnum(static_cast<unsigned char>(s[e])) || s[e] == '_')) ++e;
      out.push_back({Token::ident, std::string(s.substr(i, e - i)), line});
      i = e;
    } else if (std::isdigit(static_cast<unsigned char>(c))) {
      std::size_t e = i;
      while (e < s.size() && (std::isalnum(static_cast<unsigned char>(s[e])) || s[e] == '.')) ++e;
      out.push_back({Token::number, std::string(s.substr(i, e - i)), line});
      i = e;
    } else if (c == '"') {
      std::size_t e = i + 1;
      while (e < s.size() && s[e] != '"') e += s[e] == '\\' ? 2 : 1;
      if (e >= s.size()) throw error("a string that never ends");
      out.push_back({Token::string, std::string(s.substr(i + 1, e - i - 1)), line});
      i = e + 1;
    } else if (s.substr(i, 2) == "::") {
      out.push_back({Token::punct, std::string(s.substr(i, 2)), line});
      i += 2;
    } else if (std::string_view("{}();,<>[]=@:+-*/|&~%^").find(c) != std::string_view::npos) {
      out.push_back({Token::punct, std::string(1, c), line});
      ++i;
    } else {
      throw error(fmt::format("unexpected character '{}'", c));
    }
  }
  out.push_back({Token::end, "", line});
  return out;
}

}  // namespace

class Parser {
 public:
  Parser(Schema& schema, std::vector<Token> tokens) : s_(schema), t_(std::move(tokens)) {}

  void definitions(const std::string& scope) {
    while (!at_end() && !is("}")) definition(scope);
  }
  // A schema comes from a file: nesting (modules, sequences, parentheses) is bounded, so that a
  // hostile one cannot exhaust the stack.
  static constexpr int kMaxDepth = 64;
  [[nodiscard]] bool at_end() const { return t_[p_].kind == Token::end; }

 private:
  const Token& peek() const { return t_[p_]; }
  bool is(std::string_view text) const { return t_[p_].kind != Token::string && t_[p_].text == text; }
  [[noreturn]] void fail(const std::string& what) const {
    throw ParseError(fmt::format("line {}: {} (at '{}')", peek().line, what, at_end() ? "end of file" : peek().text));
  }
  const Token& take() {
    if (at_end()) fail("unexpected end of file");
    return t_[p_++];
  }
  void expect(std::string_view text) {
    if (!is(text)) fail(fmt::format("expected '{}'", text));
    ++p_;
  }
  bool accept(std::string_view text) {
    if (!is(text)) return false;
    ++p_;
    return true;
  }
  std::string identifier() {
    if (peek().kind != Token::ident) fail("expected a name");
    return take().text;
  }
  static std::string join(const std::string& scope, const std::string& name) { return scope.empty() ? name : scope + "::" + name; }

  // Annotations: @name or @name(...); returns @value's argument when there is one.
  std::optional<std::int64_t> annotations(const std::string& scope) {
    std::optional<std::int64_t> value;
    while (accept("@")) {
      const std::string name = identifier();
      if (accept("(")) {
        if (name == "value") {
          value = const_expr(scope);
          expect(")");
        } else {
          for (int depth = 1; depth > 0;) {
            if (is("(")) ++depth;
            if (is(")")) --depth;
            take();
          }
        }
      }
    }
    return value;
  }

  std::string scoped_name() {
    std::string name = accept("::") ? "::" : "";
    name += identifier();
    while (accept("::")) name += "::" + identifier();
    return name;
  }

  // The declared name `name` seen from `scope`: the innermost enclosing scope that declares it.
  template <class Map>
  auto resolve(const Map& map, const std::string& scope, const std::string& name) const -> decltype(map.find(name)) {
    if (name.substr(0, 2) == "::") return map.find(name.substr(2));
    std::string sc = scope;
    for (;;) {
      if (const auto it = map.find(join(sc, name)); it != map.end()) return it;
      if (sc.empty()) return map.end();
      const std::size_t cut = sc.rfind("::");
      sc = cut == std::string::npos ? "" : sc.substr(0, cut);
    }
  }

  struct Nest {
    explicit Nest(Parser& p) : p_(p) {
      if (++p_.depth_ > kMaxDepth) p_.fail(fmt::format("nested deeper than {}", kMaxDepth));
    }
    ~Nest() { --p_.depth_; }
    Parser& p_;
  };

  std::int64_t primary(const std::string& scope) {
    const Nest nest(*this);
    if (accept("(")) {
      const std::int64_t v = const_expr(scope);
      expect(")");
      return v;
    }
    if (accept("-")) {
      const std::int64_t v = primary(scope);
      if (v == std::numeric_limits<std::int64_t>::min()) fail("a constant out of range");
      return -v;
    }
    if (peek().kind == Token::number) {
      const std::string text = take().text;
      char* end = nullptr;
      const long long v = std::strtoll(text.c_str(), &end, 0);
      if (*end != '\0' && std::string_view(end) != "L" && std::string_view(end) != "UL" && std::string_view(end) != "u")
        fail(fmt::format("'{}' is not an integer constant", text));
      return v;
    }
    const std::string name = scoped_name();
    const auto it = resolve(s_.constants_, scope, name);
    if (it == s_.constants_.end()) fail(fmt::format("'{}' is not a constant declared before", name));
    return it->second;
  }
  std::int64_t const_expr(const std::string& scope) {
    std::int64_t v = primary(scope);
    for (;;) {
      bool overflow = false;
      if (accept("+")) overflow = __builtin_add_overflow(v, primary(scope), &v);
      else if (accept("-")) overflow = __builtin_sub_overflow(v, primary(scope), &v);
      else if (accept("*")) overflow = __builtin_mul_overflow(v, primary(scope), &v);
      else return v;
      if (overflow) fail("a constant expression out of range");
    }
  }

  Type type_spec(const std::string& scope) {
    const Nest nest(*this);
    Type t;
    const std::string w = identifier();
    auto set = [&](Kind k) { t.kind = k; return t; };
    if (w == "unsigned") {
      if (accept("short")) return set(Kind::uint16);
      expect("long");
      return set(accept("long") ? Kind::uint64 : Kind::uint32);
    }
    if (w == "long") {
      if (accept("long")) return set(Kind::int64);
      if (is("double")) fail("long double is not supported");
      return set(Kind::int32);
    }
    if (w == "short") return set(Kind::int16);
    if (w == "float") return set(Kind::float32);
    if (w == "double") return set(Kind::float64);
    if (w == "boolean") return set(Kind::boolean);
    if (w == "char") return set(Kind::char8);
    if (w == "octet") return set(Kind::octet);
    if (w == "int8") return set(Kind::int8);
    if (w == "uint8") return set(Kind::uint8);
    if (w == "int16") return set(Kind::int16);
    if (w == "uint16") return set(Kind::uint16);
    if (w == "int32") return set(Kind::int32);
    if (w == "uint32") return set(Kind::uint32);
    if (w == "int64") return set(Kind::int64);
    if (w == "uint64") return set(Kind::uint64);
    if (w == "string") {
      t.kind = Kind::string;
      if (accept("<")) {
        t.bound = static_cast<std::uint64_t>(const_expr(scope));
        expect(">");
      }
      return t;
    }
    if (w == "sequence") {
      t.kind = Kind::sequence;
      expect("<");
      t.element = std::make_shared<Type>(type_spec(scope));
      if (accept(",")) t.bound = static_cast<std::uint64_t>(const_expr(scope));
      expect(">");
      return t;
    }
    if (w == "wchar" || w == "wstring" || w == "any" || w == "fixed" || w == "map" || w == "Object")
      fail(fmt::format("the IDL type '{}' is not supported", w));
    --p_;
    const std::string name = scoped_name();
    if (const auto it = resolve(s_.typedefs_, scope, name); it != s_.typedefs_.end()) return it->second;
    if (const auto it = resolve(s_.structs_, scope, name); it != s_.structs_.end()) {
      t.kind = Kind::structure;
      t.structure = it->second.get();
      return t;
    }
    if (const auto it = resolve(s_.enums_, scope, name); it != s_.enums_.end()) {
      t.kind = Kind::enumeration;
      t.enumeration = it->second.get();
      return t;
    }
    fail(fmt::format("'{}' is not a type declared before", name));
  }

  std::vector<std::uint64_t> dims(const std::string& scope) {
    std::vector<std::uint64_t> d;
    while (accept("[")) {
      const std::int64_t n = const_expr(scope);
      if (n <= 0) fail("an array dimension must be positive");
      d.push_back(static_cast<std::uint64_t>(n));
      expect("]");
    }
    return d;
  }

  void definition(const std::string& scope) {
    annotations(scope);
    if (accept(";")) return;
    const std::string w = identifier();
    if (w == "module") {
      const Nest nest(*this);
      const std::string name = join(scope, identifier());
      expect("{");
      definitions(name);
      expect("}");
      accept(";");
    } else if (w == "const") {
      type_spec(scope);
      const std::string name = join(scope, identifier());
      expect("=");
      if (peek().kind == Token::string) take();  // a string constant: not a bound, not needed
      else s_.constants_[name] = const_expr(scope);
      expect(";");
    } else if (w == "struct") {
      const std::string name = join(scope, identifier());
      if (accept(";")) return;  // a forward declaration
      if (is(":")) fail("struct inheritance is not supported");
      auto st = std::make_unique<Struct>();
      st->name = name;
      expect("{");
      while (!accept("}")) {
        annotations(scope);
        const Type base = type_spec(scope);
        do {
          Member m{identifier(), base};
          // `Pair x[3]` with `typedef P Pair[2]`: three Pairs, each P[2] (dims outermost first).
          auto d = dims(scope);
          d.insert(d.end(), base.dims.begin(), base.dims.end());
          m.type.dims = std::move(d);
          st->members.push_back(std::move(m));
        } while (accept(","));
        expect(";");
      }
      accept(";");
      if (st->members.empty()) fail(fmt::format("struct {} has no members", name));
      declare(name);
      s_.structs_[name] = std::move(st);
    } else if (w == "enum") {
      auto en = std::make_unique<Enum>();
      en->name = join(scope, identifier());
      expect("{");
      std::int64_t next = 0;
      do {
        if (is("}")) break;
        const auto value = annotations(scope);
        const std::string e = identifier();
        next = value.value_or(next);
        en->values.emplace_back(e, next);
        s_.constants_[join(scope, e)] = next;  // enumerators are usable as constants
        ++next;
      } while (accept(","));
      expect("}");
      accept(";");
      const std::string name = en->name;
      if (en->values.empty()) fail(fmt::format("enum {} has no enumerators", name));
      declare(name);
      s_.enums_[name] = std::move(en);
    } else if (w == "typedef") {
      Type t = type_spec(scope);
      const std::string name = join(scope, identifier());
      auto d = dims(scope);
      d.insert(d.end(), t.dims.begin(), t.dims.end());
      t.dims = std::move(d);
      expect(";");
      declare(name);
      s_.typedefs_[name] = t;
    } else if (w == "union" || w == "bitset" || w == "bitmask" || w == "interface" || w == "valuetype" || w == "exception") {
      fail(fmt::format("'{}' is not supported", w));
    } else {
      --p_;
      fail("expected a module, const, struct, enum or typedef");
    }
  }

  // A name is declared once: a second struct of the same name would leave the members that point at
  // the first one dangling.
  void declare(const std::string& name) {
    if (s_.structs_.count(name) || s_.enums_.count(name) || s_.typedefs_.count(name)) fail(fmt::format("'{}' is declared twice", name));
  }

  Schema& s_;
  std::vector<Token> t_;
  std::size_t p_ = 0;
  int depth_ = 0;
};

Schema Schema::parse(std::string_view text) {
  Schema s;
  Parser p(s, lex(text));
  p.definitions("");
  if (!p.at_end()) throw ParseError("a '}' with no module or struct open");
  return s;
}

}  // namespace swarm::recording::idl
