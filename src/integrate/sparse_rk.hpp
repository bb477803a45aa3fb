#pragma once
// Boost.Odeint's generic Runge-Kutta steppers (RKF78 here) form every stage
// as a weighted sum over all earlier stages, zero weights included: of the
// 117 weights of RKF78's stages, solution and error estimate, 38 are zero
// (the error estimate uses 4 of 13). These are odeint's two customisation
// points, Operations and Algebra, made to skip them: the operations keep
// their weights in an array, and the algebra sums only the nonzero ones,
// element by element in odeint's order. Adding a zero term changes no sum
// of finite numbers (x + 0 * k == x, up to the sign of a zero), so the
// results are odeint's, bit for bit, as long as the compiler does not fuse
// multiply-adds (it would fuse odeint's longer sums differently). This
// build does not: x86-64 without -march has no FMA instruction. Where a
// skipped weight meets an infinite k odeint would give NaN, the sum here the
// finite rest; both end in a rejected step or a non-finite state.
//
// Hidden visibility: the instantiations stay inside the library, so no
// other object's copy can interpose them.
#include <boost/numeric/odeint.hpp>

#include <array>
#include <cstddef>
#include <type_traits>
#include <utility>

#pragma GCC visibility push(hidden)

namespace stsp::detail {

template <std::size_t N>
struct SparseScaleSum {
  using result_type = void;
  std::array<double, N> alpha;

  template <class... A>
  explicit SparseScaleSum(A... a) : alpha{static_cast<double>(a)...} {
    static_assert(sizeof...(A) == N);
  }

  // Per element, for an algebra that does not know this type: odeint's sum.
  template <class T1, class... T>
  void operator()(T1& t1, const T&... t) const {
    t1 = apply(std::index_sequence_for<T...>{}, t...);
  }

 private:
  template <std::size_t... I, class... T>
  double apply(std::index_sequence<I...>, const T&... t) const {
    return (... + (alpha[I] * t));
  }
};

// N for a sum derived from SparseScaleSum<N> (odeint derives its stage sums
// from the operations' ones), 0 for any other operation.
template <std::size_t N>
constexpr std::size_t sparse_terms(const SparseScaleSum<N>*) {
  return N;
}
constexpr std::size_t sparse_terms(const void*) { return 0; }
template <class Op>
inline constexpr std::size_t kSparseTerms = sparse_terms(static_cast<const Op*>(nullptr));

// odeint names its sums scale_sum1 ... scale_sum14 (the weights' types are
// all double here).
struct SparseOperations : boost::numeric::odeint::default_operations {
#define STSP_SPARSE_SCALE_SUM(n)                                           \
  template <class... F>                                                    \
  struct scale_sum##n : SparseScaleSum<n> {                                \
    template <class... A>                                                  \
    explicit scale_sum##n(A... a) : SparseScaleSum<n>(a...) {}             \
  };
  STSP_SPARSE_SCALE_SUM(1)
  STSP_SPARSE_SCALE_SUM(2)
  STSP_SPARSE_SCALE_SUM(3)
  STSP_SPARSE_SCALE_SUM(4)
  STSP_SPARSE_SCALE_SUM(5)
  STSP_SPARSE_SCALE_SUM(6)
  STSP_SPARSE_SCALE_SUM(7)
  STSP_SPARSE_SCALE_SUM(8)
  STSP_SPARSE_SCALE_SUM(9)
  STSP_SPARSE_SCALE_SUM(10)
  STSP_SPARSE_SCALE_SUM(11)
  STSP_SPARSE_SCALE_SUM(12)
  STSP_SPARSE_SCALE_SUM(13)
  STSP_SPARSE_SCALE_SUM(14)
#undef STSP_SPARSE_SCALE_SUM
};

namespace sparse_rk {

// out[i] = c[0] p[0][i] + c[1] p[1][i] + ... (left to right), M terms.
template <std::size_t M>
void weighted_sum(double* __restrict out, const double* c, const double* const* p,
                  std::size_t size) {
  std::array<const double*, M> q;
  std::array<double, M> w;
  for (std::size_t k = 0; k < M; ++k) {
    q[k] = p[k];
    w[k] = c[k];
  }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC ivdep
#endif
  for (std::size_t i = 0; i < size; ++i) {
    double acc = w[0] * q[0][i];
    for (std::size_t k = 1; k < M; ++k) acc += w[k] * q[k][i];
    out[i] = acc;
  }
}

template <std::size_t... M>
constexpr auto weighted_sums(std::index_sequence<M...>) {
  using Fn = void (*)(double*, const double*, const double* const*, std::size_t);
  return std::array<Fn, sizeof...(M)>{&weighted_sum<M + 1>...};
}

}  // namespace sparse_rk

// Base: odeint's algebra for the state type (array_algebra, range_algebra).
// Its for_each2 ... for_each15 apply an operation element by element; with
// one of the sums above, only the nonzero terms are summed.
template <class Base>
struct SparseAlgebra : Base {
  template <class Op, class Out, class... In>
  static void sum(const Op& op, Out& out, In&... in) {
    constexpr std::size_t n = kSparseTerms<Op>;
    static_assert(n == sizeof...(In));
    const std::array<const double*, n> src{in.data()...};
    const std::size_t size = out.size();
    // odeint may sum into one of its terms: then odeint's element loop.
    bool aliased = false;
    for (const double* s : src) aliased = aliased || s == out.data();
    if (aliased) {
      for (std::size_t i = 0; i < size; ++i) op(out[i], in[i]...);
      return;
    }
    std::array<double, n> c{};
    std::array<const double*, n> p{};
    std::size_t m = 0;
    for (std::size_t k = 0; k < n; ++k)
      if (op.alpha[k] != 0) {
        c[m] = op.alpha[k];
        p[m++] = src[k];
      }
    if (m == 0) {
      for (std::size_t i = 0; i < size; ++i) out[i] = 0.0;
      return;
    }
    static constexpr auto table = sparse_rk::weighted_sums(std::make_index_sequence<n>{});
    table[m - 1](out.data(), c.data(), p.data(), size);
  }

  template <class S1, class S2, class Op>
  static void for_each2(S1& s1, S2& s2, Op op) {
    if constexpr (kSparseTerms<Op> != 0) sum(op, s1, s2);
    else Base::for_each2(s1, s2, op);
  }
  template <class S1, class S2, class S3, class Op>
  static void for_each3(S1& s1, S2& s2, S3& s3, Op op) {
    if constexpr (kSparseTerms<Op> != 0) sum(op, s1, s2, s3);
    else Base::for_each3(s1, s2, s3, op);
  }
  template <class S1, class S2, class S3, class S4, class Op>
  static void for_each4(S1& s1, S2& s2, S3& s3, S4& s4, Op op) {
    if constexpr (kSparseTerms<Op> != 0) sum(op, s1, s2, s3, s4);
    else Base::for_each4(s1, s2, s3, s4, op);
  }
  template <class S1, class S2, class S3, class S4, class S5, class Op>
  static void for_each5(S1& s1, S2& s2, S3& s3, S4& s4, S5& s5, Op op) {
    if constexpr (kSparseTerms<Op> != 0) sum(op, s1, s2, s3, s4, s5);
    else Base::for_each5(s1, s2, s3, s4, s5, op);
  }
  template <class S1, class S2, class S3, class S4, class S5, class S6, class Op>
  static void for_each6(S1& s1, S2& s2, S3& s3, S4& s4, S5& s5, S6& s6, Op op) {
    if constexpr (kSparseTerms<Op> != 0) sum(op, s1, s2, s3, s4, s5, s6);
    else Base::for_each6(s1, s2, s3, s4, s5, s6, op);
  }
  template <class S1, class S2, class S3, class S4, class S5, class S6, class S7, class Op>
  static void for_each7(S1& s1, S2& s2, S3& s3, S4& s4, S5& s5, S6& s6, S7& s7, Op op) {
    if constexpr (kSparseTerms<Op> != 0) sum(op, s1, s2, s3, s4, s5, s6, s7);
    else Base::for_each7(s1, s2, s3, s4, s5, s6, s7, op);
  }
  template <class S1, class S2, class S3, class S4, class S5, class S6, class S7, class S8,
            class Op>
  static void for_each8(S1& s1, S2& s2, S3& s3, S4& s4, S5& s5, S6& s6, S7& s7, S8& s8, Op op) {
    if constexpr (kSparseTerms<Op> != 0) sum(op, s1, s2, s3, s4, s5, s6, s7, s8);
    else Base::for_each8(s1, s2, s3, s4, s5, s6, s7, s8, op);
  }
  template <class S1, class S2, class S3, class S4, class S5, class S6, class S7, class S8,
            class S9, class Op>
  static void for_each9(S1& s1, S2& s2, S3& s3, S4& s4, S5& s5, S6& s6, S7& s7, S8& s8, S9& s9,
                         Op op) {
    if constexpr (kSparseTerms<Op> != 0) sum(op, s1, s2, s3, s4, s5, s6, s7, s8, s9);
    else Base::for_each9(s1, s2, s3, s4, s5, s6, s7, s8, s9, op);
  }
  template <class S1, class S2, class S3, class S4, class S5, class S6, class S7, class S8,
            class S9, class S10, class Op>
  static void for_each10(S1& s1, S2& s2, S3& s3, S4& s4, S5& s5, S6& s6, S7& s7, S8& s8, S9& s9,
                         S10& s10, Op op) {
    if constexpr (kSparseTerms<Op> != 0) sum(op, s1, s2, s3, s4, s5, s6, s7, s8, s9, s10);
    else Base::for_each10(s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, op);
  }
  template <class S1, class S2, class S3, class S4, class S5, class S6, class S7, class S8,
            class S9, class S10, class S11, class Op>
  static void for_each11(S1& s1, S2& s2, S3& s3, S4& s4, S5& s5, S6& s6, S7& s7, S8& s8, S9& s9,
                         S10& s10, S11& s11, Op op) {
    if constexpr (kSparseTerms<Op> != 0) sum(op, s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11);
    else Base::for_each11(s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, op);
  }
  template <class S1, class S2, class S3, class S4, class S5, class S6, class S7, class S8,
            class S9, class S10, class S11, class S12, class Op>
  static void for_each12(S1& s1, S2& s2, S3& s3, S4& s4, S5& s5, S6& s6, S7& s7, S8& s8, S9& s9,
                         S10& s10, S11& s11, S12& s12, Op op) {
    if constexpr (kSparseTerms<Op> != 0) sum(op, s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12);
    else Base::for_each12(s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12, op);
  }
  template <class S1, class S2, class S3, class S4, class S5, class S6, class S7, class S8,
            class S9, class S10, class S11, class S12, class S13, class Op>
  static void for_each13(S1& s1, S2& s2, S3& s3, S4& s4, S5& s5, S6& s6, S7& s7, S8& s8, S9& s9,
                         S10& s10, S11& s11, S12& s12, S13& s13, Op op) {
    if constexpr (kSparseTerms<Op> != 0) sum(op, s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12,
        s13);
    else Base::for_each13(s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12, s13, op);
  }
  template <class S1, class S2, class S3, class S4, class S5, class S6, class S7, class S8,
            class S9, class S10, class S11, class S12, class S13, class S14, class Op>
  static void for_each14(S1& s1, S2& s2, S3& s3, S4& s4, S5& s5, S6& s6, S7& s7, S8& s8, S9& s9,
                         S10& s10, S11& s11, S12& s12, S13& s13, S14& s14, Op op) {
    if constexpr (kSparseTerms<Op> != 0) sum(op, s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12,
        s13, s14);
    else Base::for_each14(s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12, s13, s14, op);
  }
  template <class S1, class S2, class S3, class S4, class S5, class S6, class S7, class S8,
            class S9, class S10, class S11, class S12, class S13, class S14, class S15, class Op>
  static void for_each15(S1& s1, S2& s2, S3& s3, S4& s4, S5& s5, S6& s6, S7& s7, S8& s8, S9& s9,
                         S10& s10, S11& s11, S12& s12, S13& s13, S14& s14, S15& s15, Op op) {
    if constexpr (kSparseTerms<Op> != 0) sum(op, s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12,
        s13, s14, s15);
    else Base::for_each15(s1, s2, s3, s4, s5, s6, s7, s8, s9, s10, s11, s12, s13, s14, s15, op);
  }
};

// Boost.Odeint's RKF78 on these.
template <class State>
using SparseRkf78 = boost::numeric::odeint::runge_kutta_fehlberg78<
    State, double, State, double,
    SparseAlgebra<typename boost::numeric::odeint::algebra_dispatcher<State>::algebra_type>,
    SparseOperations>;

}  // namespace stsp::detail

#pragma GCC visibility pop
