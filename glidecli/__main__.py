from glidecli.entry import main

main()
