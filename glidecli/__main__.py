from glidecli.cli import main

main()
