#include "cli/commands.h"
namespace prism::cli {
int runExplain(const std::vector<std::string>&) { return 2; }
}
