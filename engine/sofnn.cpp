#include "engine/sofnn.hpp"

#include <cmath>

#include "engine/sliding_mode.hpp"

namespace psplab {

namespace {

constexpr ParamField kTauPParam{
    {.name = "tau_p",
     .unit = "-",
     .min = 0,
     .max = 10,
     .default_value = 0.005,
     .meaning = "significance decay per step of a rule firing below gamma_prune: I ← I·exp(−tau_p)"},
    &ControllerParams::tau_p};
constexpr ParamField kGammaPruneParam{
    {.name = "gamma_prune",
     .unit = "-",
     .min = 0,
     .max = 1,
     .default_value = 0.1,
     .meaning = "a rule firing below this loses significance; at or above it, significance resets to 1"},
    &ControllerParams::gamma_prune};
constexpr ParamField kIThParam{{.name = "i_th",
                                .unit = "-",
                                .min = 0,
                                .max = 1,
                                .default_value = 0.1,
                                .meaning = "a rule whose significance falls below this is deleted",
                                .min_exclusive = true,
                                .max_exclusive = true},
                               &ControllerParams::i_th};

constexpr auto kSofnnParams = make_param_table(
    kK1Param, kK2Param, kD1Param, kPhiParam, kBoundaryLayerParam, kEtaXiParam, kEtaMParam, kSigmaCParam, kGammaThParam,
    kEThParam, kRMaxParam, kHParam, kTauPParam, kGammaPruneParam, kIThParam, kTorqueMaxParam);

}  // namespace

Sofnn::Sofnn() : FuzzyNeuralController(kSofnnParams) {}

std::unique_ptr<JointController> Sofnn::clone() const { return std::make_unique<Sofnn>(*this); }

void Sofnn::learn_structure(const JointSignals& /*in*/, const ControlOutput& out, double max_firing) {
  const ControllerParams& p = params();
  const double decay = std::exp(-p.tau_p);
  std::vector<FuzzyRule>& rules = mutable_rules();
  std::size_t kept = 0;
  for (std::size_t k = 0; k < rules.size(); ++k) {
    FuzzyRule& rule = rules[k];
    rule.significance = rule.firing < p.gamma_prune ? rule.significance * decay : 1.0;
    if (rule.significance < p.i_th) {
      emit(ControllerEventKind::rule_pruned, static_cast<int>(k));
    } else {
      rules[kept++] = rule;
    }
  }
  rules.resize(kept);
  const bool grows =
      max_firing < p.gamma_th && static_cast<double>(rules.size()) < p.r_max && std::abs(out.error) > p.e_th;
  if (grows) add_rule(out);
}

}  // namespace psplab
