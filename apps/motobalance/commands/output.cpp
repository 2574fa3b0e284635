// Writing the results of the design and simulate commands (rendering is report's).
#include "output.hpp"

#include <iostream>

#include "motobalance/report/csv.hpp"

namespace motobalance::cli {

void write_results(const std::string& text, const std::optional<io::OutputFile>& csv,
                   const std::vector<study::ResponseResult>& responses) {
  if (csv) csv->write(report::responses_csv(responses));
  std::cout << text;
}

}  // namespace motobalance::cli
