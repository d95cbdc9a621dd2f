# dialogue/: English utterances -> semantic requests -> answers from the goal manager
# and estimators, worded from each action's say template. Knows no particular robot.
add_library(selfassess_dialogue
  chat_script.cc
  chat_script.h
  description.cc
  description.h
  parser.cc
  parser.h
  phrase_matcher.cc
  phrase_matcher.h
  request.cc
  request.h
  responder.cc
  responder.h
  say.cc
  say.h
  words.cc
  words.h
)
add_library(selfassess::dialogue ALIAS selfassess_dialogue)
target_link_libraries(selfassess_dialogue
  PUBLIC selfassess::goalmgr fmt::fmt
)
