// Reads an IFC file with IFC++ (Debian's libifcplusplus-dev, the second reader) and
// prints "CLASS COUNT" per entity class, upper case, sorted: the test compares them with
// what our own check counted. IFC++ needs a UTF-8 locale.
#include <ifcpp/model/BuildingModel.h>
#include <ifcpp/model/BuildingObject.h>
#include <ifcpp/reader/ReaderSTEP.h>

#include <cctype>
#include <clocale>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: ifcpp_counts FILE.ifc\n";
    return 2;
  }
  std::setlocale(LC_ALL, "C.UTF-8");
  std::ifstream in(argv[1], std::ios::binary);
  if (!in) {
    std::cerr << argv[1] << ": cannot be read\n";
    return 1;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  std::string content = ss.str();
  auto model = std::make_shared<BuildingModel>();
  auto reader = std::make_shared<ReaderSTEP>();
  reader->loadModelFromString(content, model);
  std::map<std::string, int> counts;
  for (const auto& entry : model->getMapIfcEntities()) {
    std::string name = entry.second->className();
    for (auto& c : name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    ++counts[name];
  }
  for (const auto& [name, n] : counts) std::cout << name << ' ' << n << '\n';
  return counts.empty() ? 1 : 0;
}
