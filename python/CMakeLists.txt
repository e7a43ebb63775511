# The Python module sigcl._sigcl (pybind11) over libsigcl, built by `pip install .`
# (pyproject.toml, scikit-build-core). The wheel holds python/sigcl/*.py, the module and
# libsigcl.so beside it (found through the module's $ORIGIN run path).
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)
pybind11_add_module(_sigcl MODULE ${CMAKE_CURRENT_SOURCE_DIR}/bindings.cpp)
target_link_libraries(_sigcl PRIVATE sigcl_shared)
set_target_properties(_sigcl PROPERTIES INSTALL_RPATH "$ORIGIN")
install(TARGETS _sigcl LIBRARY DESTINATION sigcl COMPONENT python)
install(TARGETS sigcl_shared LIBRARY DESTINATION sigcl COMPONENT python)
