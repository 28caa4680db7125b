# quatasc_add_extension(<name> SOURCES ...): a quatasc extension, a shared library (MODULE) of
# one's own QP backends, weightings, criteria and output modes that a quatasc program loads at
# run time (`quatasc-bench --extension PATH`, Python's `quatasc.load_extension(path)`,
# quatasc::assembly::load_extension; docs/extending.md#extensions).
#
# It is compiled with quatasc's headers (and Eigen, and the sanitizer flags of the build) but
# linked against none of quatasc's libraries: those are static, and a copy of them inside the
# extension would hold registries of its own. Its calls of register_backend() & co. stay
# undefined and bind, when it is loaded, to the program that loads it, whose registries the
# program's task files, options and messages read. Used in this build tree, and by a consumer
# of the installed package after find_package(quatasc COMPONENTS assembly).
function(quatasc_add_extension name)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  if(TARGET quatasc_assembly)  # this build tree
    set(headers quatasc_assembly)
  else()                       # the installed package
    set(headers quatasc::assembly)
  endif()
  add_library(${name} MODULE ${ARG_SOURCES})
  set_target_properties(${name} PROPERTIES PREFIX "")
  target_compile_features(${name} PRIVATE cxx_std_17)
  target_include_directories(${name} PRIVATE $<TARGET_PROPERTY:${headers},INTERFACE_INCLUDE_DIRECTORIES>)
  target_link_libraries(${name} PRIVATE Eigen3::Eigen)
  if(TARGET quatasc_sanitize)  # compile and link flags only: it must be built as the program is
    target_link_libraries(${name} PRIVATE quatasc_sanitize)
  elseif(TARGET quatasc::quatasc_sanitize)
    target_link_libraries(${name} PRIVATE quatasc::quatasc_sanitize)
  endif()
endfunction()
