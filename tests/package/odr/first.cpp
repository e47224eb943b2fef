// SPDX-License-Identifier: MIT
// First of two TUs that include the whole library: a non-inline definition in a header would
// be defined twice and fail to link.
#include <granulartriax/granulartriax.hpp>

double second_unit();

int main() {
  const auto p = granulartriax::material::paper_table_1();
  const double a = p.table.constants(p.glass, p.glass).effective_youngs;
  return (a > 0 && second_unit() > 0) ? 0 : 1;
}
