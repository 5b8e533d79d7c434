// `rockcal regress --study NAME`: fits the micro-macro relations (nu, E/E*, TS/t, UCS/c, and BTS/t
// where the study ran Brazilian tests) to the lab values of a stored study and writes a
// coefficients file that `invert` and `calibrate` read (--coefficients), with R^2, AAREP, standard
// errors and the data set's identity.
#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>

#include "commands.hpp"
#include "flags.hpp"
#include "output_dir.hpp"
#include "plot.hpp"
#include "regress_files.hpp"
#include "rockcal/calibrate/regression_data.hpp"
#include "rockcal/calibrate/run_cache.hpp"
#include "rockcal/db/run_store.hpp"
#include "rockcal/regress/fit.hpp"
#include "rockcal/regress/inversion.hpp"
#include "rockcal_version.h"
#include "scene_file.hpp"
#include "study_lookup.hpp"

namespace rockcal::cli {
namespace {

struct RegressArgs {
  std::string study, db, out = "out/regress/coefficients.toml", check, base;
};

// A coefficients file's text cut into its tables: the lines above the first table, then each
// table from its header to the next ("[name]   # comment" starts one).
struct TomlTables {
  std::string head;
  std::vector<std::pair<std::string, std::string>> tables;  // name, text with its header
};
TomlTables split_tables(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("--base " + path + ": cannot be read");
  TomlTables out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.starts_with('[') && line.find(']') != std::string::npos) {
      out.tables.emplace_back(line.substr(1, line.find(']') - 1), "");
    }
    (out.tables.empty() ? out.head : out.tables.back().second) += line + "\n";
  }
  return out;
}

struct Relation {
  const regress::RelationInfo* info;
  regress::FitData data;
  regress::FitResult fit;
};

// --check: how well a coefficients file predicts the study's runs (fresh data it was not fitted
// to), against the AAREP the file reports for its own data.
void check_relations(const RegressArgs& a, const std::vector<Relation>& rel, int lab_values) {
  const regress::Relations given = read_relations(a.check);
  std::cout << fmt::format("{} ({}) on study {} ({} lab-value runs):\n", a.check, given.source,
                           a.study, lab_values);
  int above = 0;
  for (const Relation& r : rel) {
    const regress::Relation& g = given.*r.info->member;
    if (r.data.y.empty() || g.model.empty()) {
      std::cout << fmt::format(
          "  {:<9} {:<6} {}\n", r.info->table, r.info->y_name,
          r.data.y.empty() ? "no lab values in the study" : "not in the coefficients file");
      continue;
    }
    std::vector<double> predicted;
    for (const auto& x : r.data.x)
      predicted.push_back(regress::evaluate(g.model, g.coefficients, x));
    const double fresh = regress::aarep(r.data.y, predicted);
    const bool known = std::isfinite(g.reported_aarep);
    const bool within = known && fresh <= g.reported_aarep * (1 + 1e-6);  // 8 digits
    above += known && !within;
    std::cout << fmt::format("  {:<9} {:<6} n {:3d}  AAREP {:6.2f} %   reported {}   {}\n",
                             r.info->table, r.info->y_name, int(r.data.y.size()), 100 * fresh,
                             known ? fmt::format("{:6.2f} %", 100 * g.reported_aarep) : "   n/a",
                             !known   ? ""
                             : within ? "within"
                                      : "ABOVE the reported AAREP");
  }
  std::cout << (above == 0 ? "every relation predicts these runs within the AAREP it reports\n"
                           : fmt::format("{} relation(s) predict these runs worse than reported\n",
                                         above));
}

// --out names the coefficients file; an existing folder (or a path ending in /) gets
// coefficients.toml inside it. The plots go beside the file.
std::string coefficients_path(const std::string& out) {
  if (out.empty()) throw InputError("--out is empty: give the coefficients file to write");
  std::error_code ec;
  if (out.back() == '/' || std::filesystem::is_directory(out, ec))
    return (std::filesystem::path(out) / "coefficients.toml").string();
  return out;
}

void execute(const RegressArgs& given) {
  RegressArgs a = given;
  if (a.check.empty()) {
    a.out = coefficients_path(a.out);
    check_output_file("--out", a.out);  // before the store is read or anything is fitted
  }
  const OpenStudy study = open_study(a.db, a.study);
  db::RunStore& store = *study.store;
  const std::string& path = study.path;
  // The data set, from every lab value of the study (calibrate/regression_data.hpp).
  const calibrate::RegressionData data = calibrate::regression_data(store, study.id);
  std::vector<Relation> rel;
  for (std::size_t r = 0; r < std::size(regress::kRelationTables); ++r)
    rel.push_back({&regress::kRelationTables[r], data.relations[r], {}});
  const int lab_values = data.lab_values, skipped = data.skipped;
  const auto& span = data.span;
  if (!a.check.empty()) {
    check_relations(a, rel, lab_values);
    return;
  }
  // A relation no run of the study measures is left out when it is optional (BTS/t: a design
  // without Brazilian tests) or when --base holds it (copied from there), and refused otherwise.
  TomlTables base;
  if (!a.base.empty()) {
    read_relations(a.base);  // a valid coefficients file, or refused here
    base = split_tables(a.base);
  }
  std::erase_if(rel, [&](const Relation& r) {
    return r.data.y.empty() && (!r.info->required || !a.base.empty());
  });
  if (rel.empty())
    throw InputError("--study " + a.study + ": no lab value of the study measures a relation");
  for (Relation& r : rel) {
    try {
      r.fit = regress::fit(r.info->model, r.data);
    } catch (const std::invalid_argument& e) {
      throw InputError(fmt::format("--study {}: the {} relation cannot be fitted: {}", a.study,
                                   r.info->table, e.what()));
    }
    if (!r.fit.converged) {
      std::cerr << fmt::format("rockcal: the {} fit did not converge: {}\n", r.info->table,
                               r.fit.message);
      throw CLI::RuntimeError(2);
    }
  }
  const std::filesystem::path out(a.out);
  OutputFile file(a.out);
  std::ostream& f = file.stream();
  f.precision(8);
  std::string fitted_names;
  for (const Relation& r : rel)
    fitted_names += (fitted_names.empty() ? "" : ", ") + std::string(r.info->table);
  if (!a.base.empty()) {
    // The base file as it was, less the tables fitted here, which follow it.
    f << base.head << "# [" << fitted_names
      << "] below: refitted by `rockcal regress --base` to study " << a.study << " (" << lab_values
      << " lab-value runs, " << skipped << " left out, store " << path << ", code "
      << ROCKCAL_VERSION << ")\n";
    for (const auto& [name, text] : base.tables)
      if (std::none_of(rel.begin(), rel.end(),
                       [&](const Relation& r) { return name == r.info->table; }))
        f << text;
  } else {
    f << "# rockcal's micro-macro relations, fitted by `rockcal regress` to its own runs.\n"
      << "# Units inside the relations: E* in GPa, c and t in MPa.\n"
      << "source = \"rockcal regress, study " << a.study << "\"\n"
      << "# data set: " << lab_values << " lab-value runs (" << skipped
      << " runs of the study were not lab values and were left out), store " << path << ", code "
      << ROCKCAL_VERSION << "\n";
  }
  std::cout << fmt::format("relations fitted to study {} ({} lab-value runs):\n", a.study,
                           lab_values);
  for (const Relation& r : rel) {
    const auto& info = regress::model_info(r.info->model);
    f << "\n[" << r.info->table << "]   # " << r.info->y_name << ": " << info.formula
      << "; R^2 = " << r.fit.r2 << ", AAREP = " << 100 * r.fit.aarep
      << " %, n = " << r.fit.observations << "; standard errors:";
    for (double se : r.fit.standard_errors) f << ' ' << se;
    f << "\nmodel = \"" << r.info->model << "\"\ncoefficients = [";
    for (std::size_t k = 0; k < r.fit.coefficients.size(); ++k)
      f << (k ? ", " : "") << r.fit.coefficients[k];
    f << "]\naarep_percent = " << 100 * r.fit.aarep << "\nr2 = " << r.fit.r2
      << "\nobservations = " << r.fit.observations << "\n";
    std::cout << fmt::format("  {:<9} {:<6} R^2 {:.4f}  AAREP {:5.2f} %  n {:3d}  coefficients",
                             r.info->table, r.info->y_name, r.fit.r2, 100 * r.fit.aarep,
                             r.fit.observations);
    for (std::size_t k = 0; k < r.fit.coefficients.size(); ++k)
      std::cout << fmt::format(" {}={:.4g}(+-{:.2g})", info.coefficients[k], r.fit.coefficients[k],
                               r.fit.standard_errors[k]);
    // How far the thesis' coefficients (fitted on PFC2D) are from these runs, same data; the
    // thesis has no BTS relation.
    const regress::Relation theirs = regress::paper_relations().*r.info->member;
    if (!theirs.model.empty()) {
      std::vector<double> thesis_pred;
      for (const auto& x : r.data.x)
        thesis_pred.push_back(regress::evaluate(theirs.model, theirs.coefficients, x));
      const double thesis_aarep = regress::aarep(r.data.y, thesis_pred);
      std::cout << fmt::format("   (thesis coefficients on these runs: AAREP {:.2f} %)",
                               100 * thesis_aarep);
      f << "# thesis coefficients on the same runs: AAREP = " << 100 * thesis_aarep << " %\n";
    }
    std::cout << "\n";
    Series obs{"runs", r.data.y, r.fit.predicted, true};
    const double lo = *std::min_element(r.data.y.begin(), r.data.y.end());
    const double hi = *std::max_element(r.data.y.begin(), r.data.y.end());
    write_svg_plot(
        (out.parent_path() / (std::string("regress_") + r.info->table + ".svg")).string(),
        {{"predicted = observed", {lo, hi}, {lo, hi}}, obs},
        {std::string("Relation ") + r.info->table + ": predicted against observed " +
             r.info->y_name,
         std::string("observed ") + r.info->y_name, std::string("predicted ") + r.info->y_name,
         false});
    store.save_regression({0, r.info->model, "study " + a.study, r.fit.coefficients,
                           r.fit.standard_errors, r.fit.r2, r.fit.aarep, r.fit.observations});
  }
  const char* const names[] = {"k_star", "E_star_GPa", "t_MPa", "c_over_t", "phi_b_deg"};
  if (a.base.empty()) {
    f << "\n[design]   # the box of micro-parameters the runs span (c/t: c over t); outside it "
         "the relations extrapolate\n";
    for (int d = 0; d < 5; ++d)
      f << names[d] << " = [" << span[d][0] << ", " << span[d][1] << "]\n";
  } else {
    // The base's [design] stays: the relations copied from it rest on its runs.
    f << "# the study's runs of [" << fitted_names << "] span:";
    for (int d = 0; d < 5; ++d)
      f << ' ' << names[d] << " [" << span[d][0] << ", " << span[d][1] << "]";
    f << "\n";
  }
  file.close();
  std::cout << "wrote " << a.out << " (use it with --coefficients) and "
            << (out.parent_path() / "regress_*.svg").string() << "\n";
}

}  // namespace

void add_regress_command(CLI::App& app) {
  auto a = std::make_shared<RegressArgs>();
  CLI::App* c = app.add_subcommand(
      "regress", "Fit the micro-macro relations to a stored study; write a coefficients file");
  c->add_option("--study", a->study, "stored study (e.g. from rockcal sweep design)")->required();
  c->add_option("--db", a->db, "run store (default $ROCKCAL_DB or ./rockcal.db)");
  c->add_option("--out", a->out,
                "coefficients file to write (default out/regress/coefficients.toml); an existing "
                "folder gets coefficients.toml inside it; the plots go beside the file");
  c->add_option("--base", a->base,
                "a coefficients file whose relations the study has no runs for are kept as they "
                "are (e.g. add a BTS/t relation from a design of Brazilian tests to "
                "data/coefficients/rockcal_wd45.toml)")
      ->check(existing_input_file());
  c->add_option("--check", a->check,
                "instead of fitting: how well this coefficients file predicts the study's runs, "
                "against the AAREP it reports (e.g. a fresh design: sweep design --design-seed 2)")
      ->check(existing_input_file());
  c->callback([a] { execute(*a); });
}

}  // namespace rockcal::cli
