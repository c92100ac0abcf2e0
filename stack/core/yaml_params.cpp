#include "stack/core/yaml_params.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace copilot {

ParamError::ParamError(std::string file, int line, std::string key, const std::string& what)
    : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                         (key.empty() ? std::string() : key + ": ") + what),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)) {}

struct ParamReader::State {
  std::shared_ptr<const std::string> file;
  std::string path;  // key path of this map, "" at the root
  YAML::Node node;   // a map, or null for an empty document
  std::set<std::string, std::less<>> asked;
};

namespace {

int line_of(const YAML::Node& n, int fallback = 1) {
  if (!n.IsDefined()) return fallback;
  const YAML::Mark m = n.Mark();
  return m.line >= 0 ? m.line + 1 : fallback;
}

const char* kind_of(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Scalar: return "a scalar";
    default: return "an undefined node";
  }
}

std::string describe(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  return kind_of(n);
}

std::string join(const std::vector<std::string_view>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

}  // namespace

ParamReader::ParamReader(std::unique_ptr<State> state) : state_(std::move(state)) {}
ParamReader::ParamReader(ParamReader&&) noexcept = default;
ParamReader& ParamReader::operator=(ParamReader&&) noexcept = default;
ParamReader::~ParamReader() = default;

ParamReader ParamReader::from_string(const std::string& text, const std::string& name) {
  auto s = std::make_unique<State>();
  s->file = std::make_shared<const std::string>(name);
  try {
    s->node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ParamError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "not valid YAML: " + e.msg);
  }
  if (!s->node.IsMap() && !s->node.IsNull()) {
    throw ParamError(name, line_of(s->node), "", std::string("expected a map of keys at the top, got ") +
                                                     kind_of(s->node));
  }
  return ParamReader(std::move(s));
}

ParamReader ParamReader::from_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ParamError(path, 0, "", "cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  return from_string(text.str(), path);
}

namespace {

std::string join_key(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

}  // namespace

std::string ParamReader::where() const { return *state_->file + ":" + std::to_string(line_of(state_->node)); }

void ParamReader::ensure(bool ok, std::string_view key, std::string_view expectation) const {
  if (ok) return;
  const YAML::Node& map = state_->node;
  const YAML::Node n = map.IsMap() ? map[std::string(key)] : YAML::Node();
  throw ParamError(*state_->file, n.IsDefined() ? line_of(n) : line_of(state_->node), join_key(state_->path, key),
                   std::string(expectation));
}

std::vector<std::string> ParamReader::keys() const {
  std::vector<std::string> out;
  if (!state_->node.IsMap()) return out;
  for (const auto& kv : state_->node) out.push_back(kv.first.Scalar());
  return out;
}

void ParamReader::finish() {
  if (!state_->node.IsMap()) return;
  std::set<std::string, std::less<>> seen;
  for (const auto& kv : state_->node) {
    const std::string key = kv.first.Scalar();
    if (!seen.insert(key).second) {
      throw ParamError(*state_->file, line_of(kv.first), join_key(state_->path, key), "duplicate key");
    }
    if (!state_->asked.contains(key)) {
      std::vector<std::string_view> known(state_->asked.begin(), state_->asked.end());
      throw ParamError(*state_->file, line_of(kv.first), join_key(state_->path, key),
                       "unknown key" + (known.empty() ? std::string() : " (expected one of: " + join(known) + ")"));
    }
  }
}

namespace {

// Finds `key` in the reader's map; throws if required and absent. Returns an
// undefined node when optional and absent.
YAML::Node lookup(ParamReader::State& s, std::string_view key, Presence p) {
  s.asked.emplace(key);
  // const: yaml-cpp's non-const operator[] may insert. An absent key gives an
  // invalid ("zombie") node, which may be copied and asked IsDefined() only.
  const YAML::Node& map = s.node;
  const YAML::Node n = map.IsMap() ? map[std::string(key)] : YAML::Node(YAML::NodeType::Undefined);
  if ((!n.IsDefined() || n.IsNull()) && p == Presence::kRequired) {
    throw ParamError(*s.file, line_of(s.node), join_key(s.path, key), "missing required key");
  }
  return n;
}

[[noreturn]] void mistyped(const ParamReader::State& s, std::string_view key, const YAML::Node& n,
                           const std::string& expected) {
  throw ParamError(*s.file, line_of(n), join_key(s.path, key), "expected " + expected + ", got " + describe(n));
}

template <class T>
T scalar_as(const ParamReader::State& s, std::string_view key, const YAML::Node& n, const char* expected) {
  if (!n.IsScalar()) mistyped(s, key, n, expected);
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    mistyped(s, key, n, expected);
  }
}

double number_as(const ParamReader::State& s, std::string_view key, const YAML::Node& n) {
  const double v = scalar_as<double>(s, key, n, "a number");
  if (!std::isfinite(v)) mistyped(s, key, n, "a finite number");
  return v;
}

template <class T>
bool read_scalar(ParamReader::State& s, std::string_view key, T& out, Presence p, const char* expected) {
  const YAML::Node n = lookup(s, key, p);
  if (!n.IsDefined() || n.IsNull()) return false;
  out = scalar_as<T>(s, key, n, expected);
  return true;
}

template <int N>
void vector_from(const ParamReader::State& s, std::string_view key, const YAML::Node& n,
                 Eigen::Matrix<double, N, 1>& out) {
  const std::string expected = "a list of " + std::to_string(N) + " numbers";
  if (!n.IsSequence() || n.size() != static_cast<std::size_t>(N)) mistyped(s, key, n, expected);
  for (int i = 0; i < N; ++i) out[i] = number_as(s, key, n[static_cast<std::size_t>(i)]);
}

template <int N>
bool read_vector(ParamReader::State& s, std::string_view key, Eigen::Matrix<double, N, 1>& out, Presence p) {
  const YAML::Node n = lookup(s, key, p);
  if (!n.IsDefined() || n.IsNull()) return false;
  vector_from<N>(s, key, n, out);
  return true;
}

}  // namespace

bool ParamReader::field(std::string_view key, bool& out, Presence p) {
  return read_scalar(*state_, key, out, p, "true or false");
}
bool ParamReader::field(std::string_view key, int& out, Presence p) {
  return read_scalar(*state_, key, out, p, "an integer");
}
bool ParamReader::field(std::string_view key, std::int64_t& out, Presence p) {
  return read_scalar(*state_, key, out, p, "an integer");
}
bool ParamReader::field(std::string_view key, std::uint64_t& out, Presence p) {
  const YAML::Node n = lookup(*state_, key, p);
  if (!n.IsDefined() || n.IsNull()) return false;
  // yaml-cpp wraps negative numbers into unsigned ones; refuse them explicitly.
  if (n.IsScalar() && !n.Scalar().empty() && n.Scalar().front() == '-') mistyped(*state_, key, n, "an unsigned integer");
  out = scalar_as<std::uint64_t>(*state_, key, n, "an unsigned integer");
  return true;
}
bool ParamReader::field(std::string_view key, double& out, Presence p) {
  const YAML::Node n = lookup(*state_, key, p);
  if (!n.IsDefined() || n.IsNull()) return false;
  out = number_as(*state_, key, n);
  return true;
}
bool ParamReader::field(std::string_view key, std::string& out, Presence p) {
  return read_scalar(*state_, key, out, p, "a string");
}
bool ParamReader::field(std::string_view key, std::vector<double>& out, Presence p) {
  const YAML::Node n = lookup(*state_, key, p);
  if (!n.IsDefined() || n.IsNull()) return false;
  if (!n.IsSequence()) mistyped(*state_, key, n, "a list of numbers");
  out.clear();
  for (const auto& item : n) out.push_back(number_as(*state_, key, item));
  return true;
}
bool ParamReader::field(std::string_view key, std::vector<std::string>& out, Presence p) {
  const YAML::Node n = lookup(*state_, key, p);
  if (!n.IsDefined() || n.IsNull()) return false;
  if (!n.IsSequence()) mistyped(*state_, key, n, "a list of strings");
  out.clear();
  for (const auto& item : n) out.push_back(scalar_as<std::string>(*state_, key, item, "a string"));
  return true;
}
bool ParamReader::field(std::string_view key, Eigen::Vector2d& out, Presence p) {
  return read_vector<2>(*state_, key, out, p);
}
bool ParamReader::field(std::string_view key, Eigen::Vector3d& out, Presence p) {
  return read_vector<3>(*state_, key, out, p);
}

bool ParamReader::field(std::string_view key, std::vector<Eigen::Vector2d>& out, Presence p) {
  const YAML::Node n = lookup(*state_, key, p);
  if (!n.IsDefined() || n.IsNull()) return false;
  if (!n.IsSequence()) mistyped(*state_, key, n, "a list of [x, y] points");
  out.clear();
  for (const auto& item : n) {
    Eigen::Vector2d v;
    vector_from<2>(*state_, key, item, v);
    out.push_back(v);
  }
  return true;
}

std::optional<std::size_t> ParamReader::choose(std::string_view key, const std::vector<std::string_view>& names,
                                               Presence p) {
  std::string value;
  if (!read_scalar(*state_, key, value, p, "a string")) return std::nullopt;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == value) return i;
  }
  const YAML::Node& map = state_->node;
  mistyped(*state_, key, map[std::string(key)], "one of " + join(names));
}

std::optional<ParamReader> ParamReader::enter(std::string_view key, Presence p) {
  const YAML::Node n = lookup(*state_, key, p);
  if (!n.IsDefined() || n.IsNull()) return std::nullopt;
  if (!n.IsMap()) mistyped(*state_, key, n, "a map");
  auto child = std::make_unique<State>();
  child->file = state_->file;
  child->path = join_key(state_->path, key);
  child->node = n;
  return ParamReader(std::move(child));
}

std::optional<std::vector<ParamReader>> ParamReader::enter_list(std::string_view key, Presence p) {
  const YAML::Node n = lookup(*state_, key, p);
  if (!n.IsDefined() || n.IsNull()) return std::nullopt;
  if (!n.IsSequence()) mistyped(*state_, key, n, "a list");
  std::vector<ParamReader> items;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const YAML::Node item = n[i];
    const std::string item_key = std::string(key) + "[" + std::to_string(i) + "]";
    if (!item.IsMap()) mistyped(*state_, item_key, item, "a map");
    auto child = std::make_unique<State>();
    child->file = state_->file;
    child->path = join_key(state_->path, item_key);
    child->node = item;
    items.push_back(ParamReader(std::move(child)));
  }
  return items;
}

}  // namespace copilot
