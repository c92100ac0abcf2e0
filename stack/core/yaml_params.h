#pragma once
// Strict YAML loading of parameter structs (DESIGN.md "Parameters").
//
// A struct opts in with a free function found by ADL:
//
//   void load(ParamReader& r, DoorValidationParams& p) {
//     r.field("min_width_m", p.min_width_m);            // optional: keeps the in-class default
//     r.field("max_width_m", p.max_width_m, Presence::kRequired);
//     r.section("tracker", p.tracker);                  // nested struct
//   }
//
// Every key in the file must be consumed: an unknown key, a missing required
// key, a value of the wrong type, a duplicate key or a YAML syntax error
// throws ParamError naming the file, the line and the full key path
// ("chair.yaml:12: sensors.left.fx: expected a number, got 'abc'").

#include <Eigen/Core>

#include <cstdint>
#include <initializer_list>
#include <iterator>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace copilot {

class ParamError : public std::runtime_error {
 public:
  // line is 1-based; 0 when the error concerns the whole file.
  ParamError(std::string file, int line, std::string key, const std::string& what);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

enum class Presence { kOptional, kRequired };

class ParamReader {
 public:
  // Parses a file; throws ParamError if it cannot be read or is not YAML.
  static ParamReader from_file(const std::string& path);
  // Parses text; `name` stands for the file in error messages.
  static ParamReader from_string(const std::string& text, const std::string& name);

  ParamReader(ParamReader&&) noexcept;
  ParamReader& operator=(ParamReader&&) noexcept;
  ~ParamReader();

  // Reads one scalar or list field. An absent optional key leaves `out` unchanged.
  // Returns true if the key was present.
  bool field(std::string_view key, bool& out, Presence p = Presence::kOptional);
  bool field(std::string_view key, int& out, Presence p = Presence::kOptional);
  bool field(std::string_view key, std::int64_t& out, Presence p = Presence::kOptional);
  bool field(std::string_view key, std::uint64_t& out, Presence p = Presence::kOptional);
  bool field(std::string_view key, double& out, Presence p = Presence::kOptional);
  bool field(std::string_view key, std::string& out, Presence p = Presence::kOptional);
  bool field(std::string_view key, std::vector<double>& out, Presence p = Presence::kOptional);
  bool field(std::string_view key, std::vector<std::string>& out, Presence p = Presence::kOptional);
  bool field(std::string_view key, Eigen::Vector2d& out, Presence p = Presence::kOptional);
  bool field(std::string_view key, Eigen::Vector3d& out, Presence p = Presence::kOptional);
  bool field(std::string_view key, std::vector<Eigen::Vector2d>& out, Presence p = Presence::kOptional);

  // Reads a string that must be one of the names in `table` (pairs of name and
  // value, e.g. an array of std::pair<const char*, E>) and stores the value.
  template <class E, class Table>
  bool choice(std::string_view key, E& out, const Table& table, Presence p = Presence::kOptional) {
    std::vector<std::string_view> labels;
    for (const auto& entry : table) labels.push_back(entry.first);
    const std::optional<std::size_t> i = choose(key, labels, p);
    if (!i) return false;
    out = std::next(std::begin(table), static_cast<std::ptrdiff_t>(*i))->second;
    return true;
  }
  template <class E>
  bool choice(std::string_view key, E& out, std::initializer_list<std::pair<std::string_view, E>> table,
              Presence p = Presence::kOptional) {
    return choice<E, std::initializer_list<std::pair<std::string_view, E>>>(key, out, table, p);
  }

  // Reads a nested map into a struct with its own load(ParamReader&, T&).
  template <class T>
  bool section(std::string_view key, T& out, Presence p = Presence::kOptional) {
    std::optional<ParamReader> child = enter(key, p);
    if (!child) return false;
    load(*child, out);
    child->finish();
    return true;
  }

  // Reads a list of maps, each into a T with its own load(ParamReader&, T&).
  template <class T>
  bool list(std::string_view key, std::vector<T>& out, Presence p = Presence::kOptional) {
    std::optional<std::vector<ParamReader>> items = enter_list(key, p);
    if (!items) return false;
    out.clear();
    for (auto& item : *items) {
      T value{};
      load(item, value);
      item.finish();
      out.push_back(std::move(value));
    }
    return true;
  }

  // The keys of this map, in file order (for maps keyed by name, such as sensors).
  std::vector<std::string> keys() const;

  // Throws ParamError at `key`'s line unless `ok`: for range and consistency
  // checks inside load(), e.g. ensure(p.width_m > 0, "width_m", "must be positive").
  void ensure(bool ok, std::string_view key, std::string_view expectation) const;

  // Throws for any key of this map that no field()/section()/list() asked for.
  void finish();

  // "file:line" of this map, for messages.
  std::string where() const;

  struct State;  // opaque: the YAML node and the keys asked for

 private:
  explicit ParamReader(std::unique_ptr<State> state);
  std::optional<ParamReader> enter(std::string_view key, Presence p);
  std::optional<std::vector<ParamReader>> enter_list(std::string_view key, Presence p);
  std::optional<std::size_t> choose(std::string_view key, const std::vector<std::string_view>& names, Presence p);

  std::unique_ptr<State> state_;
};

// Loads a whole file into T (default-constructed, then load()), rejecting unknown keys.
template <class T>
T load_params_file(const std::string& path) {
  T value{};
  ParamReader reader = ParamReader::from_file(path);
  load(reader, value);
  reader.finish();
  return value;
}

template <class T>
T load_params_string(const std::string& text, const std::string& name) {
  T value{};
  ParamReader reader = ParamReader::from_string(text, name);
  load(reader, value);
  reader.finish();
  return value;
}

}  // namespace copilot
