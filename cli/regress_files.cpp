#include "regress_files.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <set>
#include <sstream>

#include "default_coefficients.h"
#include "input_file.hpp"
#include "rockcal/regress/fit.hpp"
#include "scene_file.hpp"

namespace rockcal::cli {
namespace {

toml::table parse(const std::string& path) { return parse_toml_file(path); }

void only_keys(const toml::table& t, const std::string& path, const std::string& where,
               const std::set<std::string>& allowed) {
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError(path + ": unknown key " + where + key + " (allowed: " + list + ")");
    }
  }
}

regress::Relation relation(const toml::table& root, const std::string& path,
                           const std::string& name) {
  const toml::table* t = root[name].as_table();
  if (!t) throw InputError(path + ": missing table [" + name + "]");
  only_keys(*t, path, name + ".", {"model", "coefficients", "aarep_percent", "r2", "observations"});
  regress::Relation r;
  auto model = (*t)["model"].value<std::string>();
  if (!model) throw InputError(path + ": " + name + ".model must be a model name");
  r.model = *model;
  const regress::ModelInfo* info = nullptr;
  try {
    info = &regress::model_info(r.model);
  } catch (const std::invalid_argument& e) {
    throw InputError(path + ": " + name + ".model: " + e.what());
  }
  const toml::array* c = (*t)["coefficients"].as_array();
  if (!c || c->size() != info->coefficients.size())
    throw InputError(path + ": " + name + ".coefficients must be an array of " +
                     std::to_string(info->coefficients.size()) + " numbers for model " + r.model);
  for (const auto& v : *c) {
    auto x = v.value<double>();
    if (!x || !std::isfinite(*x))
      throw InputError(path + ": " + name + ".coefficients must be finite numbers");
    r.coefficients.push_back(*x);
  }
  if (const auto* node = t->get("aarep_percent")) {
    const auto x = node->value<double>();
    if (!x || !(*x >= 0 && *x <= 1000))
      throw InputError(path + ": " + name + ".aarep_percent must be a number in [0, 1000]");
    r.reported_aarep = *x / 100;
  }
  // Fit quality as the fit reported it: for people, but still checked.
  if (const auto* node = t->get("r2");
      node && !(node->value<double>() && *node->value<double>() <= 1))
    throw InputError(path + ": " + name + ".r2 must be a number <= 1");
  if (const auto* node = t->get("observations");
      node && !(node->is_integer() && *node->value<std::int64_t>() >= 1))
    throw InputError(path + ": " + name + ".observations must be an integer >= 1");
  return r;
}

// [design]: the box the relations were fitted on, each key an array [low, high].
regress::DesignBox design_box(const toml::table& root, const std::string& path) {
  regress::DesignBox box;
  const toml::table* t = root["design"].as_table();
  if (!t) return box;
  only_keys(*t, path, "design.", {"k_star", "E_star_GPa", "t_MPa", "c_over_t", "phi_b_deg"});
  const std::pair<const char*, std::array<double, 2>*> fields[] = {{"k_star", &box.k_star},
                                                                   {"E_star_GPa", &box.E_star_GPa},
                                                                   {"t_MPa", &box.t_MPa},
                                                                   {"c_over_t", &box.c_over_t},
                                                                   {"phi_b_deg", &box.phi_b_deg}};
  for (const auto& [name, range] : fields) {
    const toml::array* a = (*t)[name].as_array();
    const auto lo = a && a->size() == 2 ? (*a)[0].value<double>() : std::nullopt;
    const auto hi = a && a->size() == 2 ? (*a)[1].value<double>() : std::nullopt;
    if (!lo || !hi || !(*lo >= 0 && *lo <= *hi && std::isfinite(*hi)))
      throw InputError(path + ": design." + name +
                       " must be an array [low, high] of finite numbers with 0 <= low <= high");
    *range = {*lo, *hi};
  }
  return box;
}

regress::Relations relations_from(const toml::table& root, const std::string& path) {
  std::set<std::string> tables = {"source", "design"};
  for (const regress::RelationInfo& info : regress::kRelationTables) tables.insert(info.table);
  only_keys(root, path, "", tables);
  regress::Relations r;
  for (const regress::RelationInfo& info : regress::kRelationTables)
    if (info.required || root.get(info.table)) r.*info.member = relation(root, path, info.table);
  if (const toml::node* source = root.get("source"); source && !source->is_string())
    throw InputError(path + ": source must be a string (where the coefficients come from)");
  r.source = root["source"].value_or(path);
  r.design = design_box(root, path);
  return r;
}

}  // namespace

regress::Relations read_relations(const std::string& path) {
  return relations_from(parse(path), path);
}

regress::Relations default_relations() {
  // Parsed once; a malformed built-in file is a build defect, caught by the tests.
  static const regress::Relations relations = [] {
    const toml::table root = toml::parse(std::string_view(kDefaultCoefficientsToml),
                                         std::string_view(kDefaultCoefficientsName));
    return relations_from(root, std::string("built-in ") + kDefaultCoefficientsName);
  }();
  return relations;
}

}  // namespace rockcal::cli
