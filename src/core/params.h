// Typed technique parameters: what the registry declares (ParamSpec) and what a render uses
// (ParamValues). The config, the CLI, the GL uniforms and the CPU twins all read these.
#pragma once
#include <glm/glm.hpp>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace shadelab {

// Choice: one of named options; stored (and passed to GLSL) as the option's index.
enum class ParamType { Float, Int, Bool, Color, Direction, Choice };
const char* paramTypeName(ParamType t);

using ParamValue = std::variant<float, int, bool, glm::vec3>;

struct ParamSpec {
  std::string name;     // snake_case; the GLSL uniform is "u_" + name
  ParamType type;
  ParamValue def;
  double min = 0, max = 0;  // inclusive; per component for Color; unused for Bool and Direction
  std::string unit;         // "" for dimensionless
  std::string help;         // one line
  std::vector<std::string> choices;  // Choice only
  // Values `shadelab bench` tries (one parameter varied at a time, the rest at their defaults);
  // empty: the default only. Meant for representation parameters (size, order, samples).
  std::vector<ParamValue> sweep;
  // The parameter changes what is approximated (a material's exponent), not only how: the bench
  // renders the reference again for each of its sweep values.
  bool sweepChangesReference = false;
  // Settings each sweep value needs besides itself (a parameter only one method reads: SH order
  // under method 1): every case of the sweep sets these too, and its label says so.
  std::vector<std::pair<std::string, ParamValue>> sweepWith;
  // Only the shader and the twin read it, never the precompute: the app moves it (a slider along
  // a prefiltered chain) without precomputing again.
  bool shadingOnly = false;
  ParamSpec sweeping(std::vector<ParamValue> values) const {
    ParamSpec s = *this;
    s.sweep = std::move(values);
    return s;
  }
  ParamSpec sweepingWith(std::vector<ParamValue> values, std::string param, ParamValue value) const {
    ParamSpec s = sweeping(std::move(values));
    s.sweepWith.emplace_back(std::move(param), value);
    return s;
  }
  ParamSpec shading() const {
    ParamSpec s = *this;
    s.shadingOnly = true;
    return s;
  }
  ParamSpec sweepingMaterial(std::vector<ParamValue> values) const {
    ParamSpec s = sweeping(std::move(values));
    s.sweepChangesReference = true;
    return s;
  }

  static ParamSpec real(std::string n, float d, double lo, double hi, std::string unit, std::string help);
  static ParamSpec integer(std::string n, int d, int lo, int hi, std::string unit, std::string help);
  static ParamSpec flag(std::string n, bool d, std::string help);
  static ParamSpec color(std::string n, glm::vec3 d, double lo, double hi, std::string unit, std::string help);
  // A direction is any non-zero vector; it is normalised when used.
  static ParamSpec direction(std::string n, glm::vec3 d, std::string help);
  static ParamSpec choice(std::string n, std::vector<std::string> options, int d, std::string help);
  int choiceIndex(const std::string& option) const;  // -1 when not an option

  // "" when v is acceptable, else why not (for error messages).
  std::string check(const ParamValue& v) const;
  std::string rangeText() const;  // "[0, 1] sr" style, for list and errors
};

// Given parameters that nothing reads at the other values (a seed-chain setting under
// chain = 'accurate'), and the choice that decides it: its name and the options under which the
// first of them is read ("'seed'"); choice "" when none does. names empty: every given one is read.
struct UnreadParams {
  std::vector<std::string> names;
  std::string choice, readWith;
};

std::string formatValue(const ParamValue& v);
std::string formatValue(const ParamSpec& spec, const ParamValue& v);  // a Choice by its name

class ParamValues {
 public:
  ParamValues() = default;
  explicit ParamValues(const std::vector<ParamSpec>& specs);  // all defaults
  void set(const std::string& name, ParamValue v) { values_[name] = v, given_.insert(name); }
  // Whether `name` was set (from a config, a flag, a sweep, the panel) rather than defaulted.
  bool given(const std::string& name) const { return given_.count(name) > 0; }
  const std::map<std::string, ParamValue>& all() const { return values_; }
  // The values of `names` only: what a precompute may read (Technique::prepare), so that one
  // reading a parameter its key leaves out fails at once rather than a store handing back a
  // precompute made at another value.
  ParamValues only(const std::vector<std::string>& names) const;
  float real(const std::string& n) const;
  int integer(const std::string& n) const;
  bool flag(const std::string& n) const;
  glm::vec3 vec(const std::string& n) const;  // Color or Direction (stored normalised)
  // A Choice's option by name ("cube"), so code binds options by name, never by their index in
  // the row; the values must have been made from the specs.
  const std::string& choice(const std::string& n) const;
  // The Choice `n` as what `named` pairs its option with. `named` names every option of the spec
  // once, in any order, so an option added to or renamed in the row fails here (an assertion)
  // rather than falling to a default: p.choiceAs<Horizon>("horizon", {{"clip", Horizon::Clip}, ...}).
  template <class T>
  T choiceAs(const std::string& n, std::initializer_list<std::pair<std::string_view, T>> named) const {
    std::vector<std::string_view> names;
    for (const auto& e : named) names.push_back(e.first);
    return (named.begin() + namedIndex(n, names))->second;
  }
 private:
  // Where the option set for `n` stands in `names`, which must hold each of its options once.
  size_t namedIndex(const std::string& n, const std::vector<std::string_view>& names) const;
  const ParamValue& get(const std::string& n) const;
  std::map<std::string, ParamValue> values_;
  std::map<std::string, std::vector<std::string>> options_;  // each Choice's options, from its spec
  std::set<std::string> given_;
};

}  // namespace shadelab
