# Writes the man pages, one per command, from the commands' own --help with help2man:
# imutrack.1.gz, imutrack-replay.1.gz, imutrack-calibrate-bias.1.gz, ... The commands are read
# from the help's "Subcommands:" lists, so a new one gets its page without an edit here.
#   cmake -DIMUTRACK=path/to/imutrack -DHELP2MAN=... -DGZIP=... -DVERSION=0.2.0 -DOUT=dir -P man_pages.cmake
foreach(var IMUTRACK HELP2MAN GZIP VERSION OUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "man_pages.cmake: -D${var}=... is needed")
  endif()
endforeach()
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}/wrappers")

# The help of `imutrack WORDS... --help`, and the subcommands it lists as "name<spaces>summary".
function(read_help words out_help out_names out_summaries)
  execute_process(COMMAND "${IMUTRACK}" ${words} --help OUTPUT_VARIABLE help RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "man_pages.cmake: imutrack ${words} --help failed: ${rc}")
  endif()
  set(names "")
  set(summaries "")
  string(REGEX MATCH "\nSubcommands:\n(.*)" listing "${help}")
  if(listing)
    string(REPLACE "\n" ";" lines "${CMAKE_MATCH_1}")
    foreach(line IN LISTS lines)
      if(line MATCHES "^  ([a-z][a-z0-9-]*)  +(.*)$")
        list(APPEND names "${CMAKE_MATCH_1}")
        string(REPLACE ";" "," summary "${CMAKE_MATCH_2}")
        list(APPEND summaries "${summary}")
      endif()
    endforeach()
  endif()
  set(${out_help} "${help}" PARENT_SCOPE)
  set(${out_names} "${names}" PARENT_SCOPE)
  set(${out_summaries} "${summaries}" PARENT_SCOPE)
endfunction()

# Every command as "word word ...|summary", the top level first.
read_help("" top_help top_names top_summaries)
string(REGEX MATCH "^([^\n]*)" first_line "${top_help}")
string(REGEX REPLACE "^imutrack: " "" top_summary "${first_line}")
set(commands "|${top_summary}")
foreach(name summary IN ZIP_LISTS top_names top_summaries)
  list(APPEND commands "${name}|${summary}")
  read_help("${name}" help sub_names sub_summaries)
  foreach(sub sub_summary IN ZIP_LISTS sub_names sub_summaries)
    list(APPEND commands "${name} ${sub}|${sub_summary}")
  endforeach()
endforeach()

# Every page's SEE ALSO names the others and the documentation.
set(pages "")
foreach(command IN LISTS commands)
  string(REGEX REPLACE "\\|.*" "" words "${command}")
  string(REPLACE " " "-" suffix "${words}")
  if(suffix)
    list(APPEND pages "imutrack-${suffix}")
  else()
    list(APPEND pages "imutrack")
  endif()
endforeach()
list(TRANSFORM pages APPEND "(1)" OUTPUT_VARIABLE see_also)
list(JOIN see_also ", " see_also)
file(WRITE "${OUT}/wrappers/see_also.h2m"
     "[SEE ALSO]\n${see_also}\n.PP\nThe guides are in /usr/share/doc/imutrack (or PREFIX/share/doc/imutrack): "
     "replay.md, devices.md, daemon.md, protocol.md, calibration.md, formats.md.\n")

foreach(command page IN ZIP_LISTS commands pages)
  string(REGEX REPLACE "\\|.*" "" words "${command}")
  string(REGEX REPLACE "^[^|]*\\|" "" summary "${command}")
  # help2man names the page after the program it runs, and the help's usage line shows argv[0]:
  # a wrapper named for the page runs `imutrack WORDS...` as "imutrack".
  set(wrapper "${OUT}/wrappers/${page}")
  file(WRITE "${wrapper}" "#!/bin/bash\nexec -a imutrack \"${IMUTRACK}\" ${words} \"$@\"\n")
  file(CHMOD "${wrapper}" PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)
  execute_process(
    COMMAND "${HELP2MAN}" --no-info --no-discard-stderr --section=1 "--name=${summary}"
            "--version-string=${VERSION}" "--source=imutrack ${VERSION}"
            "--include=${OUT}/wrappers/see_also.h2m" "--output=${OUT}/${page}.1" "${wrapper}"
    RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "man_pages.cmake: help2man failed for ${page}: ${rc}")
  endif()
  # gzip -9n: no name or time stamp in the file, so the same help gives the same bytes.
  execute_process(COMMAND "${GZIP}" -9nf "${OUT}/${page}.1" RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "man_pages.cmake: gzip failed for ${page}.1: ${rc}")
  endif()
endforeach()
file(REMOVE_RECURSE "${OUT}/wrappers")
list(LENGTH pages count)
message(STATUS "man pages: ${count} in ${OUT}")
