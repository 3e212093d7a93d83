#include "gouge/material.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace gouge {

double damping_factor_from_restitution(double restitution) {
  // β = ln e / √(ln² e + π²); the factor −2√(5/6) β is ≥ 0 for e ≤ 1.
  const double log_e = std::log(restitution);
  const double beta = log_e / std::sqrt(log_e * log_e + std::numbers::pi * std::numbers::pi);
  return -2.0 * std::sqrt(5.0 / 6.0) * beta;
}

namespace {
void require(bool ok, const std::string& what, double value, const char* allowed) {
  if (!ok) {
    throw std::invalid_argument(what + " = " + std::to_string(value) +
                                " is out of range; allowed: " + allowed);
  }
}
}  // namespace

int MaterialTable::add(const Material& material) {
  const std::string prefix = "material '" + material.name + "' ";
  require(material.youngs_modulus > 0.0 && std::isfinite(material.youngs_modulus),
          prefix + "youngs_modulus", material.youngs_modulus, "a finite value > 0 Pa");
  require(material.poisson_ratio >= 0.0 && material.poisson_ratio < 0.5, prefix + "poisson_ratio",
          material.poisson_ratio, "0 <= nu < 0.5");
  require(material.density > 0.0 && std::isfinite(material.density), prefix + "density",
          material.density, "a finite value > 0 kg/m^3");
  const std::size_t old_size = materials_.size();
  const std::size_t new_size = old_size + 1;
  std::vector<Interaction> grown(new_size * new_size);
  for (std::size_t a = 0; a < old_size; ++a)
    for (std::size_t b = 0; b < old_size; ++b)
      grown[a * new_size + b] = interactions_[a * old_size + b];
  interactions_ = std::move(grown);
  materials_.push_back(material);
  return static_cast<int>(old_size);
}

void MaterialTable::check_index(int index, const char* what) const {
  if (index < 0 || index >= size()) {
    throw std::out_of_range(std::string(what) + " index " + std::to_string(index) +
                            " is not a material (have " + std::to_string(size()) + ")");
  }
}

void MaterialTable::set_interaction(int a, int b, const Interaction& interaction) {
  check_index(a, "first material");
  check_index(b, "second material");
  const std::string pair = "interaction (" + materials_[a].name + ", " + materials_[b].name + ") ";
  require(interaction.friction >= 0.0 && std::isfinite(interaction.friction), pair + "friction",
          interaction.friction, "a finite value >= 0");
  require(interaction.restitution > 0.0 && interaction.restitution <= 1.0, pair + "restitution",
          interaction.restitution, "0 < e <= 1");
  const auto n = materials_.size();
  interactions_[static_cast<std::size_t>(a) * n + b] = interaction;
  interactions_[static_cast<std::size_t>(b) * n + a] = interaction;
}

const Material& MaterialTable::material(int index) const {
  check_index(index, "material");
  return materials_[static_cast<std::size_t>(index)];
}

const Interaction& MaterialTable::interaction(int a, int b) const {
  check_index(a, "first material");
  check_index(b, "second material");
  return interactions_[static_cast<std::size_t>(a) * materials_.size() + b];
}

PairMaterialConstants MaterialTable::pair(int a, int b) const {
  const Material& first = material(a);
  const Material& second = material(b);
  const auto compliance = [](const Material& m) {
    return (1.0 - m.poisson_ratio * m.poisson_ratio) / m.youngs_modulus;
  };
  const auto shear_compliance = [](const Material& m) {
    return 2.0 * (2.0 - m.poisson_ratio) * (1.0 + m.poisson_ratio) / m.youngs_modulus;
  };
  const Interaction& interaction_ab = interaction(a, b);
  PairMaterialConstants constants;
  constants.effective_youngs_modulus = 1.0 / (compliance(first) + compliance(second));
  constants.effective_shear_modulus = 1.0 / (shear_compliance(first) + shear_compliance(second));
  constants.friction = interaction_ab.friction;
  constants.damping_factor = damping_factor_from_restitution(interaction_ab.restitution);
  return constants;
}

}  // namespace gouge
