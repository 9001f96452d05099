# Puts the packed maps (media/*/NAME.exr.slh) at media/*/NAME.exr in the page's tree, with
# glsl/ and config/: the configs name the maps as in the source tree.
file(REMOVE_RECURSE ${DATA}/stage)
file(MAKE_DIRECTORY ${DATA}/stage)
file(COPY ${SRC}/glsl ${SRC}/config DESTINATION ${DATA}/stage)
file(GLOB_RECURSE packed RELATIVE ${DATA} ${DATA}/media/*.slh)
foreach(p ${packed})
  string(REGEX REPLACE "\\.slh$" "" name ${p})
  configure_file(${DATA}/${p} ${DATA}/stage/${name} COPYONLY)
endforeach()
# The fitted LTC tables (read at run time by the techniques that use them) are already in the
# lab's packed format: copied as they are.
file(COPY ${SRC}/media/ltc DESTINATION ${DATA}/stage/media FILES_MATCHING PATTERN "*.slf" PATTERN "*.slh")
file(GLOB licences RELATIVE ${SRC} ${SRC}/media/*/license.txt)
foreach(l ${licences})
  configure_file(${SRC}/${l} ${DATA}/stage/${l} COPYONLY)
endforeach()
