# Ipopt 3.11 (Debian coinor-libipopt-dev) as the imported target mcmotion::ipopt. Headers are in
# /usr/include/coin (3.14: coin-or); they go on a SYSTEM path so -Wextra stays quiet. Only libipopt is
# linked (ipopt.pc over-links). Used by the project and by the installed package config.
#
# The condensed KKT solver (include/mcmotion/nlp/ipopt_condensed_solver.hpp) also needs Ipopt's internal
# headers, which Debian does not install: scripts/install_deps.sh unpacks them from Debian's source
# package of the same version into MCMOTION_IPOPT_SOURCE_DIR. When they are there, they go on the same
# SYSTEM path (after the installed headers, which take precedence) with BLAS and LAPACK (dsyrk, dsytrf).
if(NOT TARGET mcmotion::ipopt)
  find_path(MCMOTION_IPOPT_INCLUDE_DIR IpTNLP.hpp PATH_SUFFIXES coin coin-or)
  find_library(MCMOTION_IPOPT_LIBRARY ipopt)
  if(NOT MCMOTION_IPOPT_INCLUDE_DIR OR NOT MCMOTION_IPOPT_LIBRARY)
    message(FATAL_ERROR "Ipopt not found: install coinor-libipopt-dev")
  endif()
  set(MCMOTION_IPOPT_SOURCE_DIR "/usr/local/src/mcmotion/coinor-ipopt-3.11.9" CACHE PATH
      "Ipopt's sources of the installed version (their Ipopt/src headers), for the condensed KKT solver")
  set(_mcmotion_ipopt_src "${MCMOTION_IPOPT_SOURCE_DIR}/Ipopt/src")
  set(_mcmotion_ipopt_includes "${MCMOTION_IPOPT_INCLUDE_DIR}")
  set(_mcmotion_ipopt_libraries "${MCMOTION_IPOPT_LIBRARY}")
  find_library(MCMOTION_LAPACK_LIBRARY lapack)
  find_library(MCMOTION_BLAS_LIBRARY blas)
  if(EXISTS "${_mcmotion_ipopt_src}/Algorithm/IpAugSystemSolver.hpp" AND MCMOTION_LAPACK_LIBRARY AND
     MCMOTION_BLAS_LIBRARY)
    list(APPEND _mcmotion_ipopt_includes "${_mcmotion_ipopt_src}/Algorithm"
         "${_mcmotion_ipopt_src}/Algorithm/LinearSolvers" "${_mcmotion_ipopt_src}/LinAlg"
         "${_mcmotion_ipopt_src}/LinAlg/TMatrices")
    list(APPEND _mcmotion_ipopt_libraries "${MCMOTION_LAPACK_LIBRARY}" "${MCMOTION_BLAS_LIBRARY}")
    set(MCMOTION_HAVE_CONDENSED_KKT ON)
    if(NOT mcmotion_FIND_QUIETLY)
      message(STATUS "mcmotion: condensed KKT solver on (Ipopt's internal headers in ${_mcmotion_ipopt_src})")
    endif()
  else()
    set(MCMOTION_HAVE_CONDENSED_KKT OFF)
    message(STATUS "mcmotion: condensed KKT solver off: Ipopt's internal headers not in ${_mcmotion_ipopt_src} "
                   "or BLAS/LAPACK not found (scripts/install_deps.sh installs both)")
  endif()
  add_library(mcmotion::ipopt INTERFACE IMPORTED)
  set_target_properties(mcmotion::ipopt PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${_mcmotion_ipopt_includes}"
    INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_mcmotion_ipopt_includes}"
    INTERFACE_COMPILE_DEFINITIONS "HAVE_CSTDDEF"
    INTERFACE_LINK_LIBRARIES "${_mcmotion_ipopt_libraries}")
endif()
