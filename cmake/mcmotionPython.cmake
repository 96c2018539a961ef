# Finds the Python used for the bindings: Python_EXECUTABLE if given, else the first of the `python3` on
# PATH and /usr/bin/python3 that imports numpy and pybind11 (the interpreter on PATH may be another
# installation, e.g. pyenv, without Debian's python3-numpy and python3-pybind11). Sets
# MCMOTION_PYTHON_FOUND and, when found, the pybind11 targets and MCMOTION_PYTHON_INSTALL_DIR.
set(MCMOTION_PYTHON_FOUND OFF)
if(NOT Python_EXECUTABLE)
  find_program(_mcmotion_path_python python3)
  foreach(candidate ${_mcmotion_path_python} /usr/bin/python3)
    if(EXISTS "${candidate}")
      execute_process(COMMAND "${candidate}" -c "import numpy, pybind11" RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
      if(_rc EQUAL 0)
        set(Python_EXECUTABLE "${candidate}" CACHE FILEPATH "Python interpreter for the mcmotion bindings")
        break()
      endif()
    endif()
  endforeach()
endif()
if(Python_EXECUTABLE)
  find_package(Python 3.7 COMPONENTS Interpreter Development.Module QUIET)
  if(Python_FOUND)
    execute_process(COMMAND "${Python_EXECUTABLE}" -c "import pybind11; print(pybind11.get_cmake_dir())"
                    OUTPUT_VARIABLE _pybind11_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG QUIET HINTS "${_pybind11_dir}")
    execute_process(COMMAND "${Python_EXECUTABLE}" -c "import numpy" RESULT_VARIABLE _numpy_rc OUTPUT_QUIET ERROR_QUIET)
    if(pybind11_FOUND AND _numpy_rc EQUAL 0)
      set(MCMOTION_PYTHON_FOUND ON)
    endif()
  endif()
endif()

if(MCMOTION_PYTHON_FOUND AND NOT MCMOTION_PYTHON_INSTALL_DIR)
  # Where this interpreter looks for packages (Debian: /usr/local/lib/python3.X/dist-packages), relative to
  # the install prefix when it is inside it; otherwise the prefix's own site-packages (then set PYTHONPATH).
  execute_process(
    COMMAND "${Python_EXECUTABLE}" -c
      "import sysconfig, os, sys; p = os.path.abspath(sys.argv[1]); d = sysconfig.get_path('platlib'); \
r = os.path.relpath(d, p) if os.path.commonpath([p, d]) == p else os.path.relpath(sysconfig.get_path('platlib', 'posix_prefix', vars={'base': p, 'platbase': p}), p); print(r)"
      "${CMAKE_INSTALL_PREFIX}"
    OUTPUT_VARIABLE _dir OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(MCMOTION_PYTHON_INSTALL_DIR "${_dir}" CACHE STRING "Install folder of the Python module, relative to the prefix")
endif()
