#pragma once
// Human names of parameter types for error messages.
#include <string>
#include <type_traits>
#include <vector>

namespace pal {

template <typename T>
struct TypeName { static std::string get() { return "a value"; } };
template <> struct TypeName<bool> { static std::string get() { return "true or false"; } };
template <> struct TypeName<int> { static std::string get() { return "an integer"; } };
template <> struct TypeName<long> { static std::string get() { return "an integer"; } };
template <> struct TypeName<long long> { static std::string get() { return "an integer"; } };
template <> struct TypeName<unsigned> { static std::string get() { return "a non-negative integer"; } };
template <> struct TypeName<double> { static std::string get() { return "a number"; } };
template <> struct TypeName<float> { static std::string get() { return "a number"; } };
template <> struct TypeName<std::string> { static std::string get() { return "a string"; } };
template <typename T> struct TypeName<std::vector<T>> {
  static std::string get() { return "a list of " + TypeName<T>::get().substr(TypeName<T>::get().find(' ') + 1) + "s"; }
};
template <typename T>
std::string type_name() { return TypeName<T>::get(); }

}  // namespace pal
