# A program that uses an installed posegeo:
#   cmake --install build --prefix P
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=P && cmake --build build-example
#   build-example/posegeo_example [SUBJECT.asf TRIAL.amc[.gz]]
cmake_minimum_required(VERSION 3.20)
project(posegeo_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(posegeo 0.1 CONFIG REQUIRED)
add_executable(posegeo_example main.cpp)
target_link_libraries(posegeo_example PRIVATE posegeo::posegeo)
