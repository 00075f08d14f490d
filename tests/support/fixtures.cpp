#include "fixtures.hpp"

#include <fstream>
#include <iterator>

namespace iad::test {

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace iad::test
