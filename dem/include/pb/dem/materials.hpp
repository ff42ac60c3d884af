#pragma once
/// Materials by index with a complete symmetric table of their pairs' interactions and
/// contact-law constants. SI units.
#include <string>
#include <vector>

#include "pb/dem/contact_law.hpp"
#include "pb/dem/material.hpp"

namespace pb::dem {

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
  /// The interaction of a defined pair (either order).
  const Interaction& interaction(int a, int b) const { return interactions_[a * materials_.size() + b]; }
  /// Replaces material i's properties (its name kept) and re-derives the laws of its pairs;
  /// throws pb::Error naming `where` for a non-physical value.
  void set_material(int i, const Material& m, const std::string& where = "materials");

 private:
  std::vector<Material> materials_;
  std::vector<Interaction> interactions_;
  std::vector<PairLaw> laws_;
  std::vector<char> defined_;
  void resize_tables(std::size_t old_n);
};

}  // namespace pb::dem
