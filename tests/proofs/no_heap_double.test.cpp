// No-heap proof (STYLE.md points 3 and 5; Eigen's test/nomalloc.cpp), double: every real-time
// entry point of core/ and control/ runs without touching the heap. One TU per scalar, so each
// TU instantiates the core once and the two compile in parallel.
#define NLHINF_PROOF_SCALAR double
#include "no_heap_control.cases.hpp"
#include "no_heap_core.cases.hpp"
#include "no_heap_sampled.cases.hpp"

#include <new>
#include <vector>

TEST_CASE("the heap detector sees operator new, operator delete and Eigen's heap (negative controls)", "[no-heap]") {
  // A proof that cannot fail proves nothing. The pointers escape to an opaque function, and the
  // replaceable functions are also called directly: the optimizer may elide a new-expression whose
  // result it can see is unused (and clang -O2 does).
  std::vector<int>* v = nullptr;
  const auto with_new = nlhinf_proofs::measure([&] {
    v = new std::vector<int>(100);
    nlhinf_proofs::escape(v);
    nlhinf_proofs::escape(v->data());
  });
  CHECK(with_new.operator_new_calls == 2);  // the vector object and its buffer
  CHECK(with_new.bytes >= 100 * sizeof(int));
  CHECK(with_new.eigen_heap_allocations == 0);
  const auto with_delete = nlhinf_proofs::measure([&] { delete v; });
  CHECK(with_delete.operator_delete_calls == 2);
  CHECK(with_delete.operator_new_calls == 0);

  void* blocks[6] = {};
  const auto direct_new = nlhinf_proofs::measure([&] {
    blocks[0] = ::operator new(24);
    blocks[1] = ::operator new[](48);
    blocks[2] = ::operator new(16, std::nothrow);
    blocks[3] = ::operator new[](16, std::nothrow);
    blocks[4] = ::operator new (128, std::align_val_t{64});
    blocks[5] = ::operator new[](256, std::align_val_t{128}, std::nothrow);
    for (void* b : blocks) nlhinf_proofs::escape(b);
  });
  CHECK(direct_new.operator_new_calls == 6);
  CHECK(direct_new.bytes == 24 + 48 + 16 + 16 + 128 + 256);
  const auto direct_delete = nlhinf_proofs::measure([&] {
    ::operator delete(blocks[0]);
    ::operator delete[](blocks[1]);
    ::operator delete(blocks[2], std::nothrow);
    ::operator delete[](blocks[3], std::nothrow);
    ::operator delete (blocks[4], std::align_val_t{64});
    ::operator delete[](blocks[5], std::align_val_t{128}, std::nothrow);
  });
  CHECK(direct_delete.operator_delete_calls == 6);

  double sum = 0;
  const auto with_eigen = nlhinf_proofs::measure([&] {
    Eigen::MatrixXd m = Eigen::MatrixXd::Ones(20, 20);  // dynamic size: Eigen's aligned_malloc
    nlhinf_proofs::escape(m.data());
    sum = m.sum();
  });
  CHECK(with_eigen.eigen_heap_allocations >= 1);
  CHECK(sum == 400.0);

  // And a fixed-size computation of the same kind as the core's is clean.
  const auto fixed = nlhinf_proofs::measure([&] {
    const Eigen::Matrix<double, 9, 9> m = Eigen::Matrix<double, 9, 9>::Identity();
    nlhinf_proofs::escape(m.data());
    sum = (m * m).trace();
  });
  CHECK(fixed == nlhinf_proofs::HeapReport{});
  CHECK(sum == 9.0);
}
