# Finding ParaView's VTK for RadGather: ParaView 5.11 (Debian) is built with MPI, but nothing
# here uses MPI, and without libopenmpi-dev the MPI search fails. So skip it and give
# VTK::mpi's interface an empty MPI::MPI_C (VTK's own MPI libraries carry their libmpi
# dependency themselves). Call before find_package(ParaView) / find_package(VTK).
macro(radgather_prepare_vtk)
  set(CMAKE_DISABLE_FIND_PACKAGE_MPI ON)
  if(NOT TARGET MPI::MPI_C)
    add_library(MPI::MPI_C INTERFACE IMPORTED GLOBAL)
  endif()
endmacro()
