// Writing the results of the design and simulate commands (rendering is report's).
#include "output.hpp"

#include "commands.hpp"
#include "motobalance/report/csv.hpp"

namespace motobalance::cli {

void write_results(const std::string& text, const std::optional<io::OutputFile>& csv,
                   const std::vector<study::ResponseResult>& responses) {
  finish_with_file(text, csv, [&responses] { return report::responses_csv(responses); });
}

}  // namespace motobalance::cli
