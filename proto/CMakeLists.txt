# bdx_proto: C++ messages and gRPC stubs for bearingdx.v1 and the standard grpc.health.v1
# client side; Python stubs (for tests/python) in ${CMAKE_BINARY_DIR}/python.

find_program(BDX_PROTOC protoc REQUIRED)
find_program(BDX_GRPC_CPP_PLUGIN grpc_cpp_plugin REQUIRED)
find_program(BDX_GRPC_PYTHON_PLUGIN grpc_python_plugin)

# bdx_generate_proto(<out_cc_var> ROOT <dir> [OUT <dir>] PROTOS <relpath>...
#                    [PYTHON_OUT <dir> PY_TARGET <target>])
# Generates <name>.pb.{h,cc} and <name>.grpc.pb.{h,cc} under OUT (when given) for each PROTOS
# path (relative to ROOT); with PYTHON_OUT also <name>_pb2.py / <name>_pb2_grpc.py there, built
# by the target PY_TARGET.
function(bdx_generate_proto out_var)
  cmake_parse_arguments(G "" "ROOT;OUT;PYTHON_OUT;PY_TARGET" "PROTOS" ${ARGN})
  set(srcs)
  set(pys)
  foreach(rel ${G_PROTOS})
    string(REGEX REPLACE "\\.proto$" "" stem "${rel}")
    if(G_OUT)
    set(gen "${G_OUT}/${stem}.pb.cc" "${G_OUT}/${stem}.pb.h" "${G_OUT}/${stem}.grpc.pb.cc"
            "${G_OUT}/${stem}.grpc.pb.h")
    add_custom_command(
      OUTPUT ${gen}
      COMMAND ${CMAKE_COMMAND} -E make_directory "${G_OUT}"
      COMMAND ${BDX_PROTOC} -I "${G_ROOT}" -I "${Protobuf_INCLUDE_DIRS}"
              --cpp_out "${G_OUT}" --grpc_out "${G_OUT}"
              --plugin=protoc-gen-grpc=${BDX_GRPC_CPP_PLUGIN} "${G_ROOT}/${rel}"
      DEPENDS "${G_ROOT}/${rel}" ${BDX_PROTOC} ${BDX_GRPC_CPP_PLUGIN}
      COMMENT "protoc (C++) ${rel}" VERBATIM)
    list(APPEND srcs "${G_OUT}/${stem}.pb.cc" "${G_OUT}/${stem}.grpc.pb.cc")
    endif()
    if(G_PYTHON_OUT AND BDX_GRPC_PYTHON_PLUGIN)
      set(pygen "${G_PYTHON_OUT}/${stem}_pb2.py" "${G_PYTHON_OUT}/${stem}_pb2_grpc.py")
      add_custom_command(
        OUTPUT ${pygen}
        COMMAND ${CMAKE_COMMAND} -E make_directory "${G_PYTHON_OUT}"
        COMMAND ${BDX_PROTOC} -I "${G_ROOT}" -I "${Protobuf_INCLUDE_DIRS}"
                --python_out "${G_PYTHON_OUT}" --grpc_out "${G_PYTHON_OUT}"
                --plugin=protoc-gen-grpc=${BDX_GRPC_PYTHON_PLUGIN} "${G_ROOT}/${rel}"
        DEPENDS "${G_ROOT}/${rel}" ${BDX_PROTOC}
        COMMENT "protoc (Python) ${rel}" VERBATIM)
      list(APPEND pys ${pygen})
    endif()
  endforeach()
  set(${out_var} ${srcs} PARENT_SCOPE)
  if(G_PY_TARGET AND pys)
    add_custom_target(${G_PY_TARGET} ALL DEPENDS ${pys})
  endif()
endfunction()

set(BDX_PROTO_OUT "${CMAKE_CURRENT_BINARY_DIR}/gen")
set(BDX_PYTHON_STUBS_DIR "${CMAKE_BINARY_DIR}/python" CACHE INTERNAL "Python stubs")
bdx_generate_proto(bdx_proto_srcs
  ROOT "${CMAKE_CURRENT_SOURCE_DIR}" OUT "${BDX_PROTO_OUT}"
  PYTHON_OUT "${BDX_PYTHON_STUBS_DIR}" PY_TARGET bdx_proto_python
  PROTOS bearingdx/v1/bearing.proto bearingdx/v1/diagnosis.proto
         bearingdx/v1/database_admin.proto bearingdx/v1/assets.proto)
# The health protocol's C++ client stubs (the server side is gRPC's own). No Python here: a
# generated grpc/ folder would shadow the grpcio package; tests/service.cmake makes its own.
bdx_generate_proto(bdx_health_srcs
  ROOT "${CMAKE_CURRENT_SOURCE_DIR}" OUT "${BDX_PROTO_OUT}" PROTOS grpc/health/v1/health.proto)
list(APPEND bdx_proto_srcs ${bdx_health_srcs})

add_library(bdx_proto ${bdx_proto_srcs})
# Generated code is not ours to warn about.
target_compile_options(bdx_proto PRIVATE -w)
target_include_directories(bdx_proto PUBLIC "${BDX_PROTO_OUT}")
target_link_libraries(bdx_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
# Conversions between engine value types and their messages, shared by diagd and diagctl.
add_library(bdx_proto_convert location_convert.cc bearing_convert.cc evidence_convert.cc)
target_link_libraries(bdx_proto_convert PUBLIC bdx_proto bdx_core)
