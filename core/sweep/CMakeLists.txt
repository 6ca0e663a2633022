# libzmpctl_sweep: spec, expansion, child runs, metrics, results, report of `zmpctl sweep`.
# A tool, not framework: the command line, zmpctl-sweep-mpi and the tests link it.
file(GLOB ZMPCTL_SWEEP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(zmpctl_sweep STATIC ${ZMPCTL_SWEEP_SOURCES})
target_include_directories(zmpctl_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/core/src)  # the core's strict JSON reader (json_reader.hpp)
# zmpctl_analyze: the analytic stability boundary of a gain axis; zmpctl_view: report.html.
target_link_libraries(zmpctl_sweep PUBLIC zmpctl::core PRIVATE zmpctl_app_support zmpctl::analyze zmpctl_view)
add_dependencies(zmpctl_sweep zmpctl_sdk_version)
zmpctl_warnings(zmpctl_sweep)

# zmpctl-sweep-mpi: the same sweep over the ranks of an MPI job (Boost.MPI + OpenMPI). A separate
# executable, so that zmpctl itself never links MPI; skipped with a message when either is absent.
option(ZMPCTL_WITH_MPI "Build zmpctl-sweep-mpi (skipped with a message if Boost.MPI or MPI is not found)" ON)
if(ZMPCTL_WITH_MPI)
  find_package(MPI QUIET COMPONENTS CXX)
  find_package(Boost 1.74 QUIET COMPONENTS mpi serialization)
  if(MPI_CXX_FOUND AND Boost_MPI_FOUND)
    add_executable(zmpctl-sweep-mpi mpi/main_mpi.cpp)
    target_link_libraries(zmpctl-sweep-mpi PRIVATE zmpctl_sweep zmpctl_app_support Boost::mpi Boost::serialization MPI::MPI_CXX CLI11::CLI11)
    set_target_properties(zmpctl-sweep-mpi PROPERTIES BUILD_RPATH "$ORIGIN/../lib" INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
    add_dependencies(zmpctl-sweep-mpi zmpctl)
    zmpctl_warnings(zmpctl-sweep-mpi)
    install(TARGETS zmpctl-sweep-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    message(STATUS "zmpctl-sweep-mpi: building with Boost.MPI ${Boost_VERSION} and MPI ${MPI_CXX_VERSION}")
  else()
    message(STATUS "zmpctl-sweep-mpi: skipped (MPI found: ${MPI_CXX_FOUND}, Boost.MPI found: ${Boost_MPI_FOUND}; apt-get install libopenmpi-dev openmpi-bin libboost-mpi-dev)")
  endif()
endif()
