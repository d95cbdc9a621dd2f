# dialogue/: English utterances -> semantic requests -> answers from the goal manager
# and the self-assessment, worded from each action's say template. Knows no robot.
selfassess_module(dialogue
  SOURCES
    chat_script.cc
    chat_script.h
    conversation.cc
    conversation.h
    description.cc
    description.h
    parser.cc
    parser.h
    phrase_matcher.cc
    phrase_matcher.h
    request.cc
    request.h
    say.cc
    say.h
    words.cc
    words.h
  PRIVATE_LIBS fmt::fmt
)
