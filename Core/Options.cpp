#include "Options.h"

#include "Error.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>
#include <strings.h>
#include <type_traits>

namespace rg {

std::vector<std::pair<std::string, std::string>> estimatorChoices() {
  std::vector<std::pair<std::string, std::string>> c;
  for (const EstimatorInfo* e : estimatorRegistry()) c.emplace_back(e->name, e->name);
  return c;
}

namespace {

std::string num(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string rangeText(const OptionInfo& i) {
  return std::string(i.loOpen ? "(" : "[") + num(i.lo) + ", " + num(i.hi) + (std::isinf(i.hi) ? ")" : "]");
}

} // namespace

std::string rangeError(const OptionInfo& i, double x) {
  const bool ok = std::isfinite(x) && (i.loOpen ? x > i.lo : x >= i.lo) && x <= i.hi;
  if (ok) return {};
  return std::string(i.name) + " (" + i.vtk + ") must be in " + rangeText(i) + ", got " + num(x);
}

namespace {

struct Validator {
  template <class T> void number(const OptionInfo& i, const T& v) {
    std::string e = rangeError(i, double(v));
    if (!e.empty()) throw Error(e);
  }
  template <class E> void choice(const OptionInfo& i, const E& v, const std::vector<std::pair<std::string, E>>& c) {
    std::string names;
    for (const auto& [name, value] : c) {
      if constexpr (std::is_same_v<E, std::string>) {
        if (strcasecmp(name.c_str(), v.c_str()) == 0) return;
      } else if (value == v) {
        return;
      }
      names += (names.empty() ? "" : ", ") + name;
    }
    std::string got;
    if constexpr (std::is_same_v<E, std::string>) got = " '" + v + "'";
    throw Error(std::string("unknown ") + i.name + " (" + i.vtk + ")" + got + ": one of " + names);
  }
};

struct Describer {
  nlohmann::json out = nlohmann::json::array();
  static nlohmann::json head(const OptionInfo& i) { return {{"name", i.name}, {"vtk", i.vtk}, {"help", i.help}}; }
  template <class T> void number(const OptionInfo& i, const T& v) {
    nlohmann::json j = head(i);
    j["type"] = std::is_integral_v<T> ? "int" : "real";
    j["default"] = v;
    j["lo"] = i.lo;
    j["hi"] = std::isinf(i.hi) ? nlohmann::json(nullptr) : nlohmann::json(i.hi);  // null: no upper limit
    j["lo_open"] = i.loOpen;
    out.push_back(j);
  }
  template <class E> void choice(const OptionInfo& i, const E& v, const std::vector<std::pair<std::string, E>>& c) {
    nlohmann::json j = head(i);
    j["type"] = "choice";
    j["choices"] = nlohmann::json::array();
    for (const auto& [name, value] : c) {
      j["choices"].push_back(name);
      if (value == v) j["default"] = name;  // the index in "choices" is the VTK / XML value
    }
    out.push_back(j);
  }
};

template <class O> void validateAll(const O& o) {
  Validator v;
  visitOptions(const_cast<O&>(o), v);  // the validator only reads
}

template <class O> nlohmann::json describe() {
  O defaults;
  Describer d;
  visitOptions(defaults, d);
  return d.out;
}

} // namespace

void validate(const MeshOptions& o) { validateAll(o); }
void validate(const RadiosityOptions& o) { validateAll(o); }
void validate(const GatherOptions& o) { validateAll(o); }

std::string optionsJson() {
  nlohmann::json j;
  j["mesh"] = describe<MeshOptions>();
  j["solve"] = describe<RadiosityOptions>();
  j["gather"] = describe<GatherOptions>();
  return j.dump(2);
}

} // namespace rg
