// Writing the results of the design and simulate commands (rendering is report's).
#include "output.hpp"

#include "motobalance/report/csv.hpp"

namespace motobalance::cli {

void write_results(const std::string& text, const std::optional<io::OutputFile>& csv,
                   const std::vector<study::ResponseResult>& responses) {
  std::optional<io::PendingFile> staged;
  if (csv) staged.emplace(csv->stage(report::responses_csv(responses)));
  std::vector<io::Pending*> outputs;
  if (staged) outputs.push_back(&*staged);
  io::finish(text, outputs);
}

}  // namespace motobalance::cli
