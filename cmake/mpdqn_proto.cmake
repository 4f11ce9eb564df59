# mpdqn_proto_library(<target> PROTOS a.proto b.proto)
# Generates C++ message and gRPC service code for the given .proto files (paths relative to
# the repository root's proto/ folder, imported as "mpdqn/v1/x.proto").
function(mpdqn_proto_library target)
  cmake_parse_arguments(ARG "" "" "PROTOS" ${ARGN})
  set(out_dir "${CMAKE_BINARY_DIR}/gen")
  set(srcs)
  foreach(proto ${ARG_PROTOS})
    get_filename_component(abs "${CMAKE_CURRENT_SOURCE_DIR}/${proto}" ABSOLUTE)
    file(RELATIVE_PATH rel "${PROJECT_SOURCE_DIR}/proto" "${abs}")
    string(REGEX REPLACE "\\.proto$" "" stem "${rel}")
    set(gen "${out_dir}/${stem}.pb.cc" "${out_dir}/${stem}.pb.h"
            "${out_dir}/${stem}.grpc.pb.cc" "${out_dir}/${stem}.grpc.pb.h"
            "${out_dir}/${stem}_mock.grpc.pb.h")
    add_custom_command(
      OUTPUT ${gen}
      COMMAND ${CMAKE_COMMAND} -E make_directory "${out_dir}"
      COMMAND protobuf::protoc
        --proto_path=${PROJECT_SOURCE_DIR}/proto
        --cpp_out=${out_dir}
        --grpc_out=generate_mock_code=true:${out_dir}
        --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
        "${abs}"
      DEPENDS "${abs}" protobuf::protoc gRPC::grpc_cpp_plugin
      COMMENT "protoc ${rel}"
      VERBATIM)
    list(APPEND srcs "${out_dir}/${stem}.pb.cc" "${out_dir}/${stem}.grpc.pb.cc")
  endforeach()
  add_library(${target} STATIC ${srcs})
  target_include_directories(${target} PUBLIC "${out_dir}")
  target_link_libraries(${target} PUBLIC protobuf::libprotobuf gRPC::grpc++)
  # Generated code is not ours to lint.
  target_compile_options(${target} PRIVATE -w)
endfunction()
