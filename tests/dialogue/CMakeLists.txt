# dialogue/: parser forms, answers, chat scripts, the paper's demonstration end to end.
selfassess_test(dialogue_test
  SOURCES
    assessment_dialogue_test.cc
    chat_script_test.cc
    demo_test.cc
    parser_test.cc
    conversation_test.cc
    say_test.cc
  LIBS selfassess::dialogue
)
