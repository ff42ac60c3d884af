#pragma once
/// Materials and material-pair interaction parameters (EDEM's "material" and
/// "interaction" tables). SI units.
#include <string>
#include <vector>

namespace pb::dem {

struct Material {
  std::string name;
  double density = 0.0;        ///< kg/m³
  double shear_modulus = 0.0;  ///< G [Pa]
  double poisson = 0.0;        ///< ν
  double youngs_modulus() const { return 2.0 * shear_modulus * (1.0 + poisson); }
};

struct Interaction {
  double restitution = 0.5;       ///< e in (0, 1]
  double friction = 0.5;          ///< sliding μ >= 0
  double rolling_friction = 0.0;  ///< μ_r >= 0
  double surface_energy = 0.0;    ///< γ [J/m²] >= 0 (JKR when > 0)
};

/// Constants of one material pair, computed once (thesis eq. 3.11, 3.19; EDEM HM no-slip).
struct PairLaw {
  double E_star = 0.0;  ///< 1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂
  double G_star = 0.0;  ///< 1/G* = 2(2−ν₁)(1+ν₁)/E₁ + 2(2−ν₂)(1+ν₂)/E₂
  double beta = 0.0;    ///< ln e / √(ln²e + π²)  (−1 for e = 0, 0 for e = 1)
  double mu = 0.0;
  double mu_r = 0.0;
  double gamma = 0.0;
  double root_st_over_sn = 0.0;  ///< √(S_t/S_n) = √(4G*/E*), for the tangential damper
};

/// Materials by index, with a complete symmetric table of pair laws.
class MaterialTable {
 public:
  /// Adds a material; throws pb::Error (naming `where`) for a duplicate name or a
  /// non-physical value.
  int add(const Material& m, const std::string& where = "materials");
  /// Sets the interaction of materials a and b (either order).
  void set_interaction(int a, int b, const Interaction& in, const std::string& where = "interactions");
  /// Index of a material by name; throws pb::Error naming `where` if unknown.
  int index(const std::string& name, const std::string& where) const;
  /// Throws pb::Error naming the first material pair with no interaction among `used`.
  void require_pairs(const std::vector<int>& used, const std::string& where) const;

  std::size_t size() const { return materials_.size(); }
  const Material& material(int i) const { return materials_[i]; }
  const PairLaw& law(int a, int b) const { return laws_[a * materials_.size() + b]; }
  bool has_pair(int a, int b) const { return defined_[a * materials_.size() + b]; }
  /// Sets the rolling friction of every defined pair (sensitivity sweeps).
  void set_rolling_friction_all(double mu_r) {
    for (std::size_t k = 0; k < laws_.size(); ++k)
      if (defined_[k]) laws_[k].mu_r = mu_r;
  }

 private:
  std::vector<Material> materials_;
  std::vector<PairLaw> laws_;
  std::vector<char> defined_;
  void resize_tables(std::size_t old_n);
};

/// PairLaw from two materials and their interaction.
PairLaw make_pair_law(const Material& a, const Material& b, const Interaction& in);

}  // namespace pb::dem
