#pragma once
// Materials and the table of material-pair interaction properties.
//
// Elastic mixing follows DESIGN §2 (and LIGGGHTS):
//   1/E* = (1-ν_i²)/E_i + (1-ν_j²)/E_j
//   1/G* = 2(2-ν_i)(1+ν_i)/E_i + 2(2-ν_j)(1+ν_j)/E_j
// Damping from the restitution coefficient e:
//   β = ln e / √(ln² e + π²),  damping_factor = −2√(5/6) β  (≥ 0; 0 for e = 1)

#include <string>
#include <vector>

namespace gouge {

struct Material {
  std::string name;
  double youngs_modulus = 0.0;  // E, Pa
  double poisson_ratio = 0.0;   // ν, dimensionless, in [0, 0.5)
  double density = 0.0;         // kg/m³
};

struct Interaction {
  double friction = 0.0;     // Coulomb coefficient μ ≥ 0
  double restitution = 1.0;  // normal coefficient of restitution e in (0, 1]
};

// Derived, per material pair; what the contact law needs besides the radii and masses.
struct PairMaterialConstants {
  double effective_youngs_modulus = 0.0;  // E*, Pa
  double effective_shear_modulus = 0.0;   // G*, Pa
  double friction = 0.0;                  // μ
  double damping_factor = 0.0;            // −2√(5/6) β, dimensionless
};

// Material-pair restitution to the damping factor −2√(5/6)β of DESIGN §2.
double damping_factor_from_restitution(double restitution);

class MaterialTable {
 public:
  // Adds a material and returns its index. Throws std::invalid_argument naming
  // the field and value when a property is out of range.
  int add(const Material& material);
  // Sets μ and e for the pair (a, b) and (b, a). Unset pairs default to μ = 0, e = 1.
  void set_interaction(int a, int b, const Interaction& interaction);

  int size() const { return static_cast<int>(materials_.size()); }
  const Material& material(int index) const;
  const Interaction& interaction(int a, int b) const;
  PairMaterialConstants pair(int a, int b) const;

 private:
  void check_index(int index, const char* what) const;
  std::vector<Material> materials_;
  std::vector<Interaction> interactions_;  // size()² entries, row-major, symmetric
};

}  // namespace gouge
