#pragma once
// The visitor of a std::variant built from lambdas: std::visit(Overloaded{[](const A&) {…}, …}, v).
namespace psplab {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;  // clang 14 (the fuzz build) has no aggregate CTAD

}  // namespace psplab
