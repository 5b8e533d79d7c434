// Inverting the paper coefficients for the four rocks of thesis Table 3.6 reproduces Table 3.7;
// an unreachable target is reported with the nearest feasible point.
#include "rockcal/regress/inversion.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace rockcal::regress {
namespace {

struct Rock {
  const char* name;
  MacroProperties target;   // Table 3.6 experimental
  MicroParameters table37;  // Table 3.7
};

const Rock kRocks[] = {
    {"Avro granite", {192.0, 13.0, 72.0, 0.200}, {2.582, 73.774, 23.102, 84.530}},
    {"Sandstone", {107.5, 11.3, 35.4, 0.252}, {3.610, 38.734, 20.509, 38.710}},
    {"Transjurane sandstone", {40.0, 2.80, 12.5, 0.300}, {4.919, 14.591, 5.184, 18.740}},
    {"Coal", {22.3, 0.88, 18.48, 0.303}, {5.015, 21.662, 1.631, 11.010}},
};

void expect_table37(const InversionResult& r, const Rock& rock) {
  EXPECT_EQ(r.status, "ok") << rock.name << ": " << r.message;
  EXPECT_NEAR(r.micro.k_star / rock.table37.k_star, 1.0, 0.005) << rock.name;
  EXPECT_NEAR(r.micro.E_star_GPa / rock.table37.E_star_GPa, 1.0, 0.005) << rock.name;
  EXPECT_NEAR(r.micro.t_MPa / rock.table37.t_MPa, 1.0, 0.005) << rock.name;
  EXPECT_NEAR(r.micro.c_MPa / rock.table37.c_MPa, 1.0, 0.005) << rock.name;
}

TEST(Inversion, SequentialReproducesTable37) {
  for (const Rock& rock : kRocks) {
    const InversionResult r = invert_sequential(paper_relations(), rock.target, 35.0);
    expect_table37(r, rock);
    for (double e : r.relative_error) EXPECT_LT(std::fabs(e), 1e-9) << rock.name;
  }
}

TEST(Inversion, NloptReproducesTable37) {
  for (const Rock& rock : kRocks) {
    const InversionResult r = invert_nlopt(paper_relations(), rock.target, 35.0);
    expect_table37(r, rock);
    for (double e : r.relative_error) EXPECT_LT(std::fabs(e), 1e-5) << rock.name;
  }
}

TEST(Inversion, UnreachablePoissonRatioGivesNearestFeasiblePoint) {
  // nu(k* = 20) = 0.155 ln 20 + 0.053 = 0.517: nu = 0.6 needs k* > 20.
  MacroProperties target{100.0, 8.0, 30.0, 0.6};
  const InversionResult s = invert_sequential(paper_relations(), target, 35.0);
  EXPECT_EQ(s.status, "out_of_range");
  EXPECT_FALSE(s.reachable);
  EXPECT_NE(s.message.find("nu = 0.6"), std::string::npos) << s.message;
  EXPECT_NEAR(s.micro.k_star, 20.0, 1e-9);
  const InversionResult n = invert_nlopt(paper_relations(), target, 35.0);
  EXPECT_EQ(n.status, "out_of_range");
  EXPECT_NEAR(n.micro.k_star, 20.0, 1e-3);
  EXPECT_NEAR(n.relative_error[0], 0.0, 1e-4);  // the other targets are still met
  EXPECT_LT(n.relative_error[3], 0.0);
}

TEST(Inversion, InvalidTargetsAreRefused) {
  EXPECT_THROW(invert_sequential(paper_relations(), {100, 8, 30, -0.1}, 35.0),
               std::invalid_argument);
  EXPECT_THROW(invert_sequential(paper_relations(), {NAN, 8, 30, 0.2}, 35.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace rockcal::regress
