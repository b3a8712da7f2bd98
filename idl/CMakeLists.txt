# The contract: IDL compiled by fastddsgen at build time into autotrans_msgs.
# Generated code lives in the build tree only.
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(AUTOTRANS_IDL_FILES common state perception planning control system)
set(AUTOTRANS_IDL_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "")
set(gen_dir ${CMAKE_BINARY_DIR}/generated/fastdds)
file(MAKE_DIRECTORY ${gen_dir})

set(idl_paths)
set(gen_sources)
foreach(name ${AUTOTRANS_IDL_FILES})
  list(APPEND idl_paths ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
endforeach()
foreach(name ${AUTOTRANS_IDL_FILES})
  set(outs ${gen_dir}/${name}.h ${gen_dir}/${name}.cxx
           ${gen_dir}/${name}PubSubTypes.h ${gen_dir}/${name}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${outs}
    COMMAND ${FASTDDSGEN} -replace -I ${CMAKE_CURRENT_SOURCE_DIR} -d ${gen_dir}
            ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl > ${gen_dir}/${name}.log
    DEPENDS ${idl_paths}
    COMMENT "fastddsgen ${name}.idl"
    VERBATIM)
  list(APPEND gen_sources ${gen_dir}/${name}.cxx ${gen_dir}/${name}PubSubTypes.cxx)
endforeach()

add_custom_command(
  OUTPUT ${gen_dir}/autotrans_reflect.hpp
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/reflect_gen.py --lang fastdds
          --out ${gen_dir}/autotrans_reflect.hpp ${idl_paths}
  DEPENDS ${idl_paths} ${CMAKE_CURRENT_SOURCE_DIR}/reflect_gen.py
  COMMENT "reflection of the contract types"
  VERBATIM)

add_library(autotrans_msgs STATIC ${gen_sources} ${gen_dir}/autotrans_reflect.hpp)
target_include_directories(autotrans_msgs SYSTEM PUBLIC ${gen_dir})
target_link_libraries(autotrans_msgs PUBLIC fastcdr fastrtps)
set_target_properties(autotrans_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)
