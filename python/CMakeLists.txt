# The Python package kiwidrive built in the build tree (build/python), for
# ctest's pytest run: the package's sources copied next to its cffi
# extension, which links this build's libkiwidrive. An installed package is
# built by pip from python/ against the installed library instead
# (docs/python.md). Sanitized and launcher builds leave it out: a Python
# interpreter cannot load a sanitized library, and valgrind would run the
# interpreter.
set(KIWI_PYTHON_OUT ${CMAKE_BINARY_DIR}/python)
file(GLOB KIWI_PYTHON_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/kiwidrive/*.py)
set(KIWI_PYTHON_STAMP ${KIWI_PYTHON_OUT}/kiwidrive/.built)
add_custom_command(OUTPUT ${KIWI_PYTHON_STAMP}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${KIWI_PYTHON_OUT}/kiwidrive
  COMMAND ${CMAKE_COMMAND} -E copy ${KIWI_PYTHON_SOURCES}
          ${KIWI_PYTHON_OUT}/kiwidrive/
  COMMAND ${CMAKE_COMMAND} -E env
          "KIWIDRIVE_INCLUDE_DIRS=${PROJECT_SOURCE_DIR}/include:${KIWI_GENERATED_INCLUDE}"
          "KIWIDRIVE_LIBRARY_DIRS=$<TARGET_FILE_DIR:kiwi>"
          ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/kiwidrive/_build.py
          ${KIWI_PYTHON_OUT}
  COMMAND ${CMAKE_COMMAND} -E touch ${KIWI_PYTHON_STAMP}
  DEPENDS kiwi ${KIWI_PYTHON_SOURCES}
  COMMENT "Python package kiwidrive (cffi) into ${KIWI_PYTHON_OUT}"
  VERBATIM)
add_custom_target(kiwi_python ALL DEPENDS ${KIWI_PYTHON_STAMP})

if(KIWI_BUILD_TESTS)
  add_test(NAME python_tests
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES ENVIRONMENT
    "PYTHONPATH=${KIWI_PYTHON_OUT};KIWI_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1;KIWI_CLI=$<$<TARGET_EXISTS:kiwi_cli>:$<TARGET_FILE:kiwi_cli>>")
endif()

# The examples of examples/python, each a test (their own asserts decide),
# drawing into build/python/figures with matplotlib's Agg when it is there.
if(KIWI_BUILD_TESTS)
  foreach(example paper_figures lqr_sampled_loop fit_robotino2 sweep_heatmap)
    add_test(NAME python_example_${example}
      COMMAND ${Python3_EXECUTABLE}
              ${PROJECT_SOURCE_DIR}/examples/python/${example}.py
              ${KIWI_PYTHON_OUT}/figures
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python_example_${example} PROPERTIES ENVIRONMENT
      "PYTHONPATH=${KIWI_PYTHON_OUT}:${PROJECT_SOURCE_DIR}/examples/python;MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
  # it designs an LQR law (SLICOT)
  if(NOT KIWI_SLICOT)
    set_tests_properties(python_example_lqr_sampled_loop PROPERTIES DISABLED TRUE)
  endif()
endif()
