#include "amcd/apps/simulate_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "amcd/apps/output_files.hpp"
#include "amcd/apps/plot.hpp"

namespace amcd::apps {


std::string simulate_plot_script(const std::vector<IntervalRow>& rows, double supply_limit, const std::string& title,
                                 const std::string& file) {
  std::string g = "set terminal pngcairo size 1000,800 font ',10'\nset output " + gnuplot_quote(file) +
                  "\nset termoption noenhanced\n$rows << EOD\n";
  for (std::size_t i = rows.size() > 1 ? 1 : 0; i < rows.size(); ++i) {
    const IntervalRow& r = rows[i];
    g += plot_data(r.rpm) + " " + plot_data(r.gppp) + " " + plot_data(r.gprms) + " " + plot_data(r.crbar) + " " + plot_data(r.cru) + "\n";
  }
  g += "EOD\n$limit << EOD\n";
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = rows.size() > 1 ? 1 : 0; i < rows.size(); ++i)
    if (std::isfinite(rows[i].rpm)) lo = std::min(lo, rows[i].rpm), hi = std::max(hi, rows[i].rpm);
  if (!(lo < hi)) lo = 0.0, hi = 1.0;
  g += format_number(lo) + " " + format_number(supply_limit) + "\n" + format_number(hi) + " " +
       format_number(supply_limit) + "\nEOD\n";
  g += "set multiplot layout 2,1 title " + gnuplot_quote(title) + "\nset grid\nset key top left opaque box\n";
  g += "set format y '%.3g'\nset xlabel 'spin rate RPM (rev/min)'\nset ylabel 'station A gap (in)'\n";
  g += "set xrange [" + format_number(lo) + ":" + format_number(hi) + "]\n";  // both panels alike
  g += "plot $rows using 1:2 with lines lw 2 lc rgb '#c0392b' title 'GPPP, peak to peak', "
       "$rows using 1:3 with lines lw 2 lc rgb '#2c7fb8' title 'GPRMS'\n";
  g += "set ylabel 'supply current (A)'\nset offsets 0, 0, graph 0.12, graph 0.05\n";
  g += "plot $rows using 1:4 with lines lw 2 lc rgb '#238b45' title 'CRBAR, mean', "
       "$rows using 1:5 with lines lw 1 lc rgb '#6a3d9a' title 'CRU, largest', "
       "$limit using 1:2 with lines lw 2 dt 2 lc rgb 'red' title " +
       gnuplot_quote("CRLIM " + plot_number(supply_limit) + " A, the supply limit") + "\nunset multiplot\n";
  return g;
}

}  // namespace amcd::apps
