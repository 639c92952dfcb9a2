#pragma once

#include <array>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace murmur::config::detail {

/// True for config structs: they list their fields with `visitFields`.
template <class T, class V, class = void>
struct HasVisitFields : std::false_type {};
template <class T, class V>
struct HasVisitFields<T, V, std::void_t<decltype(std::declval<T&>().visitFields(std::declval<V&>()))>> : std::true_type {};

/// True for structs that read a few keys of a section another process owns and checks in full
/// (`static constexpr bool kPartOfSection = true;`): the reader leaves the other keys to that owner.
template <class T, class = void>
struct IsPartOfSection : std::false_type {};
template <class T>
struct IsPartOfSection<T, std::void_t<decltype(T::kPartOfSection)>> : std::bool_constant<T::kPartOfSection> {};

/// True for structs with `validate(Issues&) const`.
template <class T, class I, class = void>
struct HasValidate : std::false_type {};
template <class T, class I>
struct HasValidate<T, I, std::void_t<decltype(std::declval<const T&>().validate(std::declval<I&>()))>> : std::true_type {};

template <class T>
struct IsVector : std::false_type {};
template <class T, class A>
struct IsVector<std::vector<T, A>> : std::true_type {};

template <class T>
struct IsEigenVector : std::false_type {};
template <class S, int N>
struct IsEigenVector<Eigen::Matrix<S, N, 1>> : std::true_type {};

/// Enum spellings, found by ADL: `enumNames(MyEnum{})` returns pairs of (value, name).
template <class E>
auto enumTable() {
  return enumNames(E{});
}

}  // namespace murmur::config::detail
