// The compiled part of the quadsmc Python package (python/quadsmc/__init__.py wraps it).
#include "bindings.hpp"

PYBIND11_MODULE(_quadsmc, m) {
  m.doc() = "quadsmc's C++ core (docs/python.md); use the quadsmc package, which wraps it.";
  quadsmc::python::BindScenario(m);
  quadsmc::python::BindRun(m);
  quadsmc::python::BindClosedLoop(m);
  quadsmc::python::BindAnalysis(m);
}
