// Included first in lavender_nn's sources in the fuzz build only (see
// CMakeLists.txt here). libtorch 1.13's headers do not compile with clang in
// C++20 against libstdc++ 12: ATen's List.h holds a std::vector<c10::IValue>
// before IValue is complete, and clang instantiates the constexpr members of
// C++20's vector at once (GCC only at the end of the file). With the build
// defining _GLIBCXX20_CONSTEXPR empty, libstdc++'s containers are the C++17
// ones (no constexpr members); dropping the feature macro below keeps
// std::string's literal operator consistent with that. Code and layout are
// the same as with constexpr members: only compile-time evaluation differs.
#pragma once

#include <type_traits>
#undef __cpp_lib_is_constant_evaluated
