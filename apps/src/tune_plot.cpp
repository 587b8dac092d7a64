#include "amcd/apps/tune_plot.hpp"

#include "amcd/apps/plot.hpp"

namespace amcd::apps {

std::string tune_plot_script(const std::string& intervals_file, const std::string& plot_file, const std::string& method) {
  const std::string d = gnuplot_quote(intervals_file);
  std::string g = "set terminal pngcairo size 1000,800 font ',10'\nset output " + gnuplot_quote(plot_file) +
                  "\nset termoption noenhanced\nset datafile separator ','\nset multiplot layout 2,1 title " +
                  gnuplot_quote("amcd tune: baseline versus tuned (" + method + ")") +
                  "\nset grid\nset key top left opaque box\nset format y '%.3g'\nset xlabel 'spin rate RPM (rev/min)'\n";
  // skip 2: the comment line and the header
  g += "set ylabel 'GPPP, station A (in)'\nplot " + d + " skip 2 using 2:3 with linespoints pt 7 ps 0.5 title 'baseline', " + d +
       " skip 2 using 2:6 with linespoints pt 5 ps 0.5 title 'tuned'\n";
  g += "set ylabel 'GPRMS, station A (in)'\nplot " + d + " skip 2 using 2:4 with linespoints pt 7 ps 0.5 title 'baseline', " +
       d + " skip 2 using 2:7 with linespoints pt 5 ps 0.5 title 'tuned'\nunset multiplot\n";
  return g;
}

}  // namespace amcd::apps
