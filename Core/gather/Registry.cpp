#include "gather/Estimator.h"
#include "Error.h"

#include <cctype>

namespace rg {

// Each estimator's file defines its info; one line below registers it.
extern const EstimatorInfo kHemisphereEstimator;   // gather/Hemisphere.cpp
extern const EstimatorInfo kNextEventEstimator;    // gather/NextEvent.cpp
extern const EstimatorInfo kFormFactorEstimator;   // gather/FormFactors.cpp
extern const EstimatorInfo kLinkEstimator;         // gather/LinkImportance.cpp
extern const EstimatorInfo kLinkMisEstimator;      // gather/LinkMis.cpp
extern const EstimatorInfo kFlatDisplay;           // gather/RadiosityDisplay.cpp
extern const EstimatorInfo kGouraudDisplay;        // gather/RadiosityDisplay.cpp

const std::vector<const EstimatorInfo*>& estimatorRegistry() {
  static const std::vector<const EstimatorInfo*> all = {
      &kHemisphereEstimator, &kNextEventEstimator, &kFormFactorEstimator,
      &kLinkEstimator,       &kFlatDisplay,        &kGouraudDisplay,      &kLinkMisEstimator,
  };
  return all;
}

static std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

int estimatorIndex(const std::string& name) {
  const std::string n = lower(name);
  const auto& r = estimatorRegistry();
  for (size_t i = 0; i < r.size(); ++i)
    if (n == r[i]->name) return int(i);
  return -1;
}

const EstimatorInfo& findEstimator(const std::string& name) {
  const int i = estimatorIndex(name);
  if (i < 0) throw Error("unknown estimator '" + name + "' (" + estimatorNames() + ")");
  return *estimatorRegistry()[size_t(i)];
}

std::string estimatorNames() {
  std::string s;
  for (const EstimatorInfo* e : estimatorRegistry()) s += (s.empty() ? "" : ", ") + std::string(e->name);
  return s;
}

} // namespace rg
