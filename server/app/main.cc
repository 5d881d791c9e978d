#include <string>
#include <vector>

#include "server/app/app.h"

int main(int argc, char** argv) {
  return autochair::server::RunAutochaird(std::vector<std::string>(argv + 1, argv + argc));
}
