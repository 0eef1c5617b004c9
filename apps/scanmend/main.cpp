// Placeholder entry point replaced when the io module lands.
#include <iostream>
int main() {
  std::cout << "scanmend " SCANMEND_VERSION "\n";
}
