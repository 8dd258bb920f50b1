from hsrwalk.cli import app

app(prog_name="hsrwalk")
