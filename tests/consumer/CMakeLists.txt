# A project outside mast that uses an installed mast, as a researcher's own code would:
#   cmake -S tests/consumer -B B -DCMAKE_PREFIX_PATH=<mast prefix> && cmake --build B && B/mast_consumer
# It needs only the components it uses (solvers, problems), neither CGAL nor MPI nor Ipopt's headers.
cmake_minimum_required(VERSION 3.21)
project(mast_consumer LANGUAGES CXX)
find_package(mast 0.1 CONFIG REQUIRED COMPONENTS solvers problems)
add_executable(mast_consumer main.cpp)
target_link_libraries(mast_consumer PRIVATE mast::problems ${CMAKE_DL_LIBS})
