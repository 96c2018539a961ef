# Ipopt 3.11 (Debian coinor-libipopt-dev) as the imported target mcmotion::ipopt. Headers are in
# /usr/include/coin (3.14: coin-or); they go on a SYSTEM path so -Wextra stays quiet. Only libipopt is
# linked (ipopt.pc over-links). Used by the project and by the installed package config.
if(NOT TARGET mcmotion::ipopt)
  find_path(MCMOTION_IPOPT_INCLUDE_DIR IpTNLP.hpp PATH_SUFFIXES coin coin-or)
  find_library(MCMOTION_IPOPT_LIBRARY ipopt)
  if(NOT MCMOTION_IPOPT_INCLUDE_DIR OR NOT MCMOTION_IPOPT_LIBRARY)
    message(FATAL_ERROR "Ipopt not found: install coinor-libipopt-dev")
  endif()
  add_library(mcmotion::ipopt INTERFACE IMPORTED)
  set_target_properties(mcmotion::ipopt PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${MCMOTION_IPOPT_INCLUDE_DIR}"
    INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${MCMOTION_IPOPT_INCLUDE_DIR}"
    INTERFACE_COMPILE_DEFINITIONS "HAVE_CSTDDEF"
    INTERFACE_LINK_LIBRARIES "${MCMOTION_IPOPT_LIBRARY}")
endif()
